#pragma once
/// @file
/// Study files (YAML) for `crashreel study`: a base simulation config (io/sim_config.hpp) and
/// the values its keys take, variant by variant:
///
///   base: ../runs/bulkhead-head-strike.yaml   # relative to the study file
///   title: bulkhead padding, A
///   vary:                          # key paths into the config, in order
///     ahead.contact.A_lb: [360, 540, 720, 900, 1080]            # a list of values, or
///     ahead.row_pitch_in: { from: 33, to: 41, step: 2 }         # a range by step
///     # restraint.slack_in: { from: 0, to: 2, count: 5 }        # or by count (ends included)
///   combine: grid                  # grid (every combination, the last key fastest) | zip
///   results: [far.hic, hic36.hic, max_head_excursion_in]       # figures of summary.json
///   plots:                         # a figure (or two: left and right) against a parameter
///     - { x: ahead.contact.A_lb, y: [far.hic, max_head_excursion_in], title: HIC against A }
///   stills: { at: [head-strike, max-excursion, 0.1], size: [480, 270] }  # 0.1: t in s
///   contact_sheet: head-strike     # which still tiles the contact sheet (default: the first)
///   movies: false
///
/// A key path is the config's keys joined by dots; where the base gives a key's short form
/// (`restraint: lap`, `occupant: hybrid2-50th`, `posture: seated.csv`), a path below it expands
/// the short form into its map (type, model, file) first. Every value of every parameter is
/// applied alone to the base and read by the config reader when the study is read, so an
/// unknown key path (named with the nearest valid one), a value of the wrong kind or out of
/// range is refused with the study file's line before anything runs; a combination the reader
/// refuses (a grid corner) is that variant's failure, recorded in the tables.

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace crashreel {

struct StudyParameter {
  std::string path;                 ///< "ahead.contact.A_lb"
  std::vector<std::string> values;  ///< each as YAML text (a scalar's text, or flow YAML)
  int line = 0;
};

struct StudyPlot {
  std::string x;               ///< a parameter's path
  std::vector<std::string> y;  ///< 1-4 figures: panels stacked on one x axis
  std::string right;           ///< a figure on a right y axis of the (single) y panel, or ""
  std::string title;
  int line = 0;
};

struct StudyStill {
  enum class Kind { kHeadStrike, kMaxExcursion, kTime } kind = Kind::kTime;
  double time = 0;   ///< s, for kTime
  std::string name;  ///< "head-strike", "max-excursion", "t0.1s"
};

struct StudySpec {
  std::filesystem::path file;  ///< the study file
  std::filesystem::path base;  ///< the base config
  std::string title;
  std::vector<StudyParameter> parameters;
  bool zip = false;                  ///< combine element by element (else the grid)
  std::vector<std::string> results;  ///< figures to tabulate (plots' figures included)
  std::vector<StudyPlot> plots;
  std::vector<StudyStill> stills;
  int still_width = 480, still_height = 270;
  int contact_sheet = 0;  ///< index into stills
  bool movies = false;
};

/// One variant: its index (0-based, the order of the grid or zip) and each parameter's value.
struct StudyVariant {
  int index = 0;
  std::vector<std::string> values;  ///< parallel to StudySpec::parameters
};

/// Reads and checks a study; `figures` are the result names a run's summary has (a result or
/// plot naming another is refused with the nearest). Throws crashreel::Error "file:line: ...".
/// `check_values` false skips reading each value on the base (what a study's own variant
/// processes do: the study was checked when it started; a value refused then is that variant's
/// failure).
StudySpec ReadStudy(const std::filesystem::path& file, const std::vector<std::string>& figures,
                    bool check_values = true);
StudySpec ParseStudy(const std::string& text, const std::filesystem::path& file,
                     const std::vector<std::string>& figures, bool check_values = true);

/// The variants in order: the grid (the first parameter slowest) or the zip.
std::vector<StudyVariant> ExpandStudy(const StudySpec& spec);

/// The base config with `values` set at their key paths, as YAML text that the config reader
/// reads (relative file names in it made absolute, so the text reads the same from anywhere).
/// Throws crashreel::Error (naming `base`) when the base cannot be read.
std::string ApplyKeyPaths(const std::filesystem::path& base,
                          const std::vector<std::pair<std::string, std::string>>& values);
/// The same on the base's text.
std::string ApplyKeyPaths(const std::string& base_text, const std::filesystem::path& base,
                          const std::vector<std::pair<std::string, std::string>>& values);

/// The variant's config text (ApplyKeyPaths of its values).
std::string VariantConfig(const StudySpec& spec, const StudyVariant& variant);

/// Every key path of a config file's leaves (maps followed, lists and scalars as leaves), each
/// with its value as YAML text.
std::vector<std::pair<std::string, std::string>> ConfigKeyPaths(const std::string& config_text,
                                                                const std::string& name);

}  // namespace crashreel
