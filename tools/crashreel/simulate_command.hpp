#pragma once
/// @file
/// `crashreel simulate CONFIG.yaml -o RUN_DIR [--quiet]`: runs the planar occupant model on a
/// config (io/sim_config.hpp) and writes RUN_DIR/poses.csv (12 segments, sled frame, inches and
/// degrees), sled.csv (segment `sled`, ground frame), channels.csv (10 kHz, the names
/// `crashreel criteria` reads), summary.json and scene.yaml (the default assets by absolute
/// path, ready for `crashreel render`). The files are written under temporary names and appear
/// together when all are complete: a failed or interrupted run leaves none of them.

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "io/doc_value.hpp"
#include "sim/dynamics/simulation.hpp"
#include "sim/kinematics/run.hpp"
#include "tools/crashreel/args.hpp"

namespace crashreel::cli {

std::vector<Flag> SimulateFlags();
/// Results go to `out`, warnings to `err` ("warning: ..." lines).
int SimulateCommand(const Arguments& a, std::ostream& out, std::ostream& err,
                    const std::filesystem::path& assets);

/// What a run directory's summary holds (also printed by `crashreel demo`).
struct RunSummary {
  double hic = 0, hic_t1 = 0, hic_t2 = 0;  ///< HIC36 of the head resultant, s
  double si = 0, head_clip3ms_g = 0, chest_clip3ms_g = 0;
  double head_peak_g = 0, chest_peak_g = 0, pelvis_peak_g = 0;
  double lap_belt_peak_lb = 0, shoulder_belt_peak_lb = 0, lumbar_compression_lb = 0;
  bool far_pass = true;
  std::string far_text;  ///< one line per check
  /// Upper-neck moment peaks (lb·ft) against the seed report's tolerances (not FAR limits);
  /// neck_text is their summary line, empty when the run has no neck_upper_my.
  double neck_flexion_lb_ft = 0, neck_extension_lb_ft = 0;
  std::string neck_text;
  std::vector<std::string> warnings;
  std::string json;
  std::filesystem::path iso_mme;  ///< the .mme written with --iso-mme, else empty
  std::filesystem::path c3d;      ///< targets.c3d written with --c3d, else empty
};

/// Simulates `config` (read from `source`) into `dir` (which must exist), returning the result
/// and its summary. A run that is numerically unstable (a non-finite state, or an energy balance
/// off by more than kEnergyRefused of the peak kinetic energy) throws Error(source, ...) before
/// anything is written; one off by more than kEnergyWarned gets a warning in the summary.
inline constexpr double kEnergyWarned = 0.01, kEnergyRefused = 0.10;
dynamics::RunResult WriteRun(const dynamics::SimulationConfig& config, const std::string& title,
                             const std::string& source, const std::filesystem::path& dir,
                             const std::filesystem::path& assets, bool progress,
                             RunSummary* summary, bool iso_mme = false, bool c3d = false);

/// The figures of a summary.json a study can tabulate and plot: dotted paths of its numbers and
/// booleans (hic36.hic, peaks.head_g, max_head_excursion_in, head_strike.t, far.pass...), and
/// `far.<measure>` for the value of a FAR check (far.hic, far.lumbar_compression,
/// far.upper_torso_strap): the measure's name in lower case, spaces as underscores.
const std::vector<std::string>& SummaryFigures();
/// A figure of a parsed summary.json; null when the run has none (no head strike, no FAR HIC).
DocValue SummaryFigure(const DocValue& summary, const std::string& figure);

/// The instant the head centre is furthest forward in the sled frame (a pose sample's time).
double HeadExcursionTime(const dynamics::RunResult& run);

/// The run's channels that have an ISO/TS 13499 code, coded: the occupant is the dummy at seat
/// position 1 of test object 1 (a sled test's single test object, as full-scale tests number
/// their vehicle), dummy type HA (FAA Hybrid II 50th male, the ATD of FAR 25.562 tests that the
/// model's 50th-percentile male stands for), filter class 0 (model signals are unfiltered).
/// Channels without a code (contact forces, lumbar_compression) are left out.
crashreel::Run IsoMmeChannels(const crashreel::Run& run);

}  // namespace crashreel::cli
