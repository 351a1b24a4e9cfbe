#pragma once
/// @file
/// From any file crashreel reads to a Run (sim/kinematics/run.hpp), and a Run to a run folder.
///
/// Formats, by name (`format:` in a scene, `--format` on the command line), chosen from the
/// extension or sniffed from the contents when not given:
///   run       a run folder: poses.csv, sled.csv, channels.csv (channels-2.csv ... for further
///             sampling rates), points.csv, events.csv, any of them (crashreel's own)
///   poses     a pose CSV (io/pose_csv.hpp): a header with a `segment` column
///   channels  a channel CSV (io/channels_csv.hpp): time_<unit> and <name>_<unit> columns
///   points    a point CSV (io/points_csv.hpp): a header with a `point` column
///   iso-mme   an ISO/TS 13499 test (io/iso_mme.hpp): a .mme, its folder, or a .zip of it
///   c3d       a C3D file (io/c3d.hpp): markers as points, analog channels; extension .c3d
///   trc       a TRC marker file (io/trc.hpp): markers as points; extension .trc
///   csv-map   any delimited text read through a mapping file (io/csv_map.hpp); chosen
///             whenever RunFileOptions::map is given
///   opensim   an OpenSim Storage table, .mot or .sto (io/opensim_storage.hpp): coordinates
///             (with the model given as `model`), body kinematics, or quaternions
///   osim      an OpenSim model (.osim) standing in its default pose (one sample at t = 0)
///   nodout    LS-DYNA's ASCII nodal histories (io/lsdyna_ascii.hpp): nodes as points
///   rbdout    LS-DYNA's ASCII rigid-body histories: rigid bodies as pose tracks
///   binout    LS-DYNA's binary output (io/binout.hpp), all its pieces: nodes and rigid bodies
///             (the three need `units`: LS-DYNA files do not record them, io/lsdyna.hpp)
/// Readers of other tools' files register here as they land.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/channels_csv.hpp"
#include "io/lsdyna.hpp"
#include "io/pose_csv.hpp"
#include "sim/kinematics/run.hpp"

namespace crashreel {

class OutputSet;

struct RunFileOptions {
  std::string format;                        ///< empty: from the extension or the contents
  std::optional<std::filesystem::path> map;  ///< mapping file for a foreign CSV
  std::string object, seat;                  ///< which occupant of a test (ISO-MME)
  /// The OpenSim model (.osim) a table of coordinates needs (also used by body kinematics
  /// tables for the bodies' mass centres).
  std::optional<std::filesystem::path> model;
  /// The deck's units, which an LS-DYNA file needs and does not record (stated by the user).
  std::optional<LsDynaUnits> units;
};

/// The names `format` accepts.
std::vector<std::string> RunFormatNames();
/// The format of `path` (options.format when given, checked against RunFormatNames()).
/// Throws crashreel::Error naming the file when it cannot tell.
std::string RunFormatOf(const std::filesystem::path& path, const RunFileOptions& options = {});
/// Reads any supported file or folder. Throws crashreel::Error "file:line: message" (text) or
/// "file: byte N: message" (binary).
Run ReadRunFile(const std::filesystem::path& path, const RunFileOptions& options = {});

/// Units of a run folder's files.
struct RunFolderUnits {
  PoseFileUnits poses;
  ChannelFileUnits channels;
  std::string points = "mm";
};
/// Adds the run's files to `files` (poses.csv when it has segment poses, sled.csv, channels.csv
/// and channels-N.csv per further time base, points.csv, events.csv), all written at Commit().
void AddRunFiles(const Run& run, OutputSet* files, const RunFolderUnits& units = {});
/// Reads a run folder (what AddRunFiles writes; at least one of its files must be there).
Run ReadRunFolder(const std::filesystem::path& dir);

/// events.csv: event,time_s,end_s,detail,value,unit (end and value may be empty).
std::string FormatEventsCsv(const std::vector<Event>& events);
std::vector<Event> ParseEventsCsv(std::string_view text, const std::string& file);

}  // namespace crashreel
