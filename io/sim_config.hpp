#pragma once
/// @file
/// Simulation configs (YAML) for `crashreel simulate`: the test condition, restraint, seat,
/// occupant and the structure ahead, read into a dynamics::SimulationConfig (the defaults are
/// its constructor's). Units are in the key names:
///
///   pulse: far25-562-test2        # a row of the FAR table, or
///   # pulse: { triangle: { peak_g: 16, rise_ms: 90, duration_ms: 171 } }
///   # pulse: { trapezoid: { peak_g: 16, rise_ms: 40, plateau_ms: 60, fall_ms: 40 } }
///   # pulse: { table: pulse.csv }  # time_s|time_ms and one acceleration column, e.g. decel_g
///   initial_speed_ft_s: 44        # default: the named row's delta-v (required otherwise)
///   pitch_deg: 0                  # sled pitch, nose up; default: the named row's
///   duration_ms: 200              # also step_ms (0.1), output_ms (1), settle_ms (300)
///   restraint: lap                # none | lap | lap-shoulder; belt_slack_in: 0
///   # restraint:                  # or a map (type required; other keys default as below)
///   #   type: lap-shoulder
///   #   slack_in: 0                 # not together with belt_slack_in
///   #   lap: { anchor_in: [-1, -12.5], stiffness_lb_in: 1500, k3_lb_in3: 0 }
///   #   shoulder: { anchor_in: [-7, -42], stiffness_lb_in: 800, k3_lb_in3: 0 }  # lap-shoulder
///   #   # a strap's measured law instead: table_in_lb: [[elongation_in, tension_lb], ...]
///   #   restitution: 0.707          # both straps; c_lb_s_in: 1.0
///   # Anchors: sled frame, inches, x forward, z down, origin on the floor below the seat's
///   # back/pan junction; |x|, |z| <= 100.
///   seat:                         # optional; contacts as in ahead, keys not given keep these
///     pan: { k1_lb_in: 160, k3_lb_in3: 200, restitution: 0.4, c_lb_s_in: 0.2, friction: 0.4 }
///     back: { k1_lb_in: 60, k3_lb_in3: 100, restitution: 0.4, c_lb_s_in: 0.2, friction: 0.3 }
///     floor: { k1_lb_in: 500, k3_lb_in3: 500, restitution: 0.4, c_lb_s_in: 0.5, friction: 0.6 }
///     knees: { k1_lb_in: 200, k3_lb_in3: 200, restitution: 0.6, c_lb_s_in: 0.1 }
///                                 # head and chest against the knees and thighs; no friction
///   occupant:                     # optional; default the GEBOD 50th male, 12 segments
///     segments:                   # by segment name: lower_torso, upper_torso, neck, head,
///                                 # right_|left_ thigh, lower_leg, upper_arm, forearm
///       head: { weight_lb: 9.29, Iyy_lb_s2_in: 0.2063 }  # Iyy: pitch inertia about the mass
///                                 # centre; weight sets the mass only (inertia kept)
///     joints:                     # by child segment: upper_torso = lumbar, neck = lower neck,
///                                 # head = head pivot, thighs = hips, lower_legs = knees,
///                                 # upper_arms = shoulders, forearms = elbows
///       lower_legs: { linear_in_lb_deg: 1, quadratic_in_lb_deg2: 1.8, stop_deg: 60,
///                     viscous_in_lb_s_deg: 0.1, dissipation: 0.7, range_deg: [-150, 0] }
///       # stop_deg: either side of the seated angle; dissipation: 0..1; range_deg: the
///       # anatomical range of the relative angle (low < high, containing the seated angle)
///       # with its stop range_quadratic_in_lb_deg2 (needed where there is none: upper arms)
///     # thighs, lower_legs, upper_arms, forearms mean both sides; a right_/left_ entry
///     # refines them whatever the order.
///   ahead:                        # optional (default: nothing ahead)
///     kind: seat                  # none | seat | bulkhead
///     row_pitch_in: 35
///     contact: { law: exponential, A_lb: 720, B_per_in: 0.71, C0_lb_s_in: 1.0 }
///     # contact: { law: polynomial, k1_lb_in: 150, k3_lb_in3: 50, restitution: 0.6,
///     #            c_lb_s_in: 0.2, friction: 0.3 }
///     # contact: { law: table, table_in_lb: [[0.5, 40], [1, 120], [2, 600]], restitution: 0.6,
///     #            c_lb_s_in: 0.2, friction: 0.3 }   # measured: linear between the points
///     #   from the origin, on with the last slope; deflections increase, forces do not fall
///     # refused when it overlaps the seated occupant (seat from 29 in, bulkhead from 33 in
///     # with the default posture), at the row_pitch_in line, naming segments and depths
///   posture: seated.csv           # optional: a pose CSV beside the config (the format of
///                                 # assets/postures/seated.csv; first sample, pitch only, the
///                                 # positions where the joint chain puts them within 1 mm), or
///   # posture: { file: seated.csv, root_in: [3.7, -20.9], pitch_deg: { right_lower_leg: 0 } }
///   #   changes the file's (default: the shipped seated) posture: the lower torso's centre
///   #   (sled frame, inches) and segment pitches (deg, sled frame, nose up)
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
