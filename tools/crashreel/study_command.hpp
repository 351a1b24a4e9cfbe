#pragma once
/// @file
/// `crashreel study STUDY.yaml -o DIR [-j N]`: the variants of a study (io/study.hpp), each a
/// run folder DIR/variants/<k>/ (config.yaml, the files of `crashreel simulate`, stills/,
/// movie.mp4, status.json), run in parallel child processes (forks of this one: no second
/// start-up of the program per variant); then DIR/study.csv,
/// DIR/study.json, DIR/plots/ (PNG and SVG) and DIR/contact-sheet.png.
///
/// Each variant is built in a hidden staging folder and renamed into place when complete, its
/// status.json (ok or failed, with the message) written last; rerunning skips the variants whose
/// folder holds a status.json and the same config.yaml. `--collect` writes the tables, plots and
/// the contact sheet from the folders as they are; `--task N [--chunk C]` runs variants N*C ..
/// N*C+C-1 in this process (what Slurm array tasks do). `--slurm`
/// submits a job array and a collect job depending on it (`--dry-run`: prints the scripts).

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "tools/crashreel/args.hpp"

namespace crashreel::cli {

std::vector<Flag> StudyFlags();
int StudyCommand(const Arguments& a, std::ostream& out, std::ostream& err,
                 const std::filesystem::path& assets);

/// The Slurm batch scripts of a study: the array (one task per chunk of variants, at most
/// `max_running` at once when > 0) and the collect job.
struct SlurmOptions {
  std::filesystem::path program, study, dir;  ///< absolute
  int variants = 0;
  int chunk = 1;
  int max_running = 0;
  std::string partition, time, memory, account;
  std::vector<std::string> extra;  ///< further `#SBATCH` options, as given
};
struct SlurmScripts {
  std::string array, collect;
  int tasks = 0;
};
SlurmScripts MakeSlurmScripts(const SlurmOptions& options);

}  // namespace crashreel::cli
