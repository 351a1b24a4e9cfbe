#pragma once
/// @file
/// Simulation configs (YAML) for `crashreel simulate`: the test condition, restraint and the
/// structure ahead, read into a dynamics::SimulationConfig. Units are in the key names:
///
///   pulse: far25-562-test2        # a row of the FAR table, or
///   # pulse: { triangle: { peak_g: 16, rise_ms: 90, duration_ms: 171 } }
///   # pulse: { trapezoid: { peak_g: 16, rise_ms: 40, plateau_ms: 60, fall_ms: 40 } }
///   # pulse: { table: pulse.csv }  # time_s|time_ms and one acceleration column, e.g. decel_g
///   initial_speed_ft_s: 44        # default: the named row's delta-v (required otherwise)
///   pitch_deg: 0                  # sled pitch, nose up; default: the named row's
///   duration_ms: 200              # also step_ms (0.1), output_ms (1), settle_ms (300)
///   restraint: lap                # none | lap | lap-shoulder; belt_slack_in: 0
///   ahead:                        # optional (default: nothing ahead)
///     kind: seat                  # none | seat | bulkhead
///     row_pitch_in: 35
///     contact: { law: exponential, A_lb: 720, B_per_in: 0.71, C0_lb_s_in: 1.0 }
///     # contact: { law: polynomial, k1_lb_in: 150, k3_lb_in3: 50, restitution: 0.6,
///     #            c_lb_s_in: 0.2, friction: 0.3 }
///
/// Unknown keys and impossible values throw crashreel::Error "file:line: message", with a
/// nearest-key suggestion for a misspelt key.

#include <filesystem>
#include <string>

#include "sim/dynamics/simulation.hpp"

namespace crashreel {

struct SimConfigFile {
  dynamics::SimulationConfig config;
  std::string pulse_name;  ///< the row name or "triangle"/"trapezoid"
};

SimConfigFile ParseSimConfig(const std::string& text, const std::string& name);
SimConfigFile ReadSimConfig(const std::filesystem::path& path);

}  // namespace crashreel
