#include "io/run_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>

#include "io/binout.hpp"
#include "io/c3d.hpp"
#include "io/csv_map.hpp"
#include "io/iso_mme.hpp"
#include "io/lsdyna_ascii.hpp"
#include "io/opensim_model.hpp"
#include "io/opensim_storage.hpp"
#include "io/output_file.hpp"
#include "io/points_csv.hpp"
#include "io/text.hpp"
#include "io/trc.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel {
namespace {

namespace fs = std::filesystem;

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The header row of a CSV text (the first record that is not blank or a comment).
std::vector<std::string> CsvHeader(std::string_view text, const std::string& file) {
  std::vector<std::string> header;
  try {
    ForEachCsvRow(text, file, [&](int, const std::vector<std::string_view>& fields) {
      for (const auto f : fields) header.emplace_back(Trim(f));
      throw 0;  // stop after the header
    });
  } catch (int) {
  }
  return header;
}

std::string SniffCsv(const fs::path& path) {
  // The header is in the first few kilobytes of any of these files.
  std::string text = ReadTextFile(path.string());
  const std::vector<std::string> header = CsvHeader(text, path.string());
  for (const std::string& h : header) {
    if (h == "segment") return "poses";
    if (h == "point") return "points";
  }
  for (const std::string& h : header)
    if (h.rfind("time_", 0) == 0) return "channels";
  return "";
}

Run RunOfPoses(PoseTrack poses, const fs::path& path) {
  Run run;
  run.source = path.string();
  run.title = path.stem().string();
  // A pose file holding the single segment `sled` is a sled track.
  if (poses.order.size() == 1 && poses.order[0] == "sled") {
    run.sled = std::move(poses.segments.at("sled"));
  } else {
    run.poses = std::move(poses);
  }
  return run;
}

std::string Num(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.12g", v);
  return buffer;
}

}  // namespace

std::vector<std::string> RunFormatNames() {
  return {"run",     "poses",   "channels", "points", "iso-mme", "c3d",   "trc",
          "csv-map", "opensim", "osim",     "nodout", "rbdout",  "binout"};
}

std::string RunFormatOf(const fs::path& path, const RunFileOptions& options) {
  const std::vector<std::string> names = RunFormatNames();
  if (!options.format.empty()) {
    if (std::find(names.begin(), names.end(), options.format) == names.end()) {
      const std::vector<std::string_view> views(names.begin(), names.end());
      throw Error(OneOfMessage("format", options.format, views));
    }
    return options.format;
  }
  std::error_code ec;
  // A mapping file says how to read the text, whatever its extension.
  if (options.map) {
    if (!fs::is_regular_file(path, ec))
      throw Error(path.string(), 0, "cannot open: no such file (a CSV to read through a map)");
    return "csv-map";
  }
  if (LooksLikeIsoMme(path)) return "iso-mme";  // a .mme, a .zip, or a folder with a .mme
  if (fs::is_directory(path, ec)) return "run";
  if (!fs::exists(path, ec)) throw Error(path.string(), 0, "cannot open: no such file or folder");
  const std::string ext = Lower(path.extension().string());
  if (ext == ".c3d") return "c3d";
  if (ext == ".trc") return "trc";
  if (ext == ".mot" || ext == ".sto") return "opensim";
  if (ext == ".osim") return "osim";
  // LS-DYNA's output files have no extension: binout by its LSDA header (or its name), the
  // ASCII files by their names (nodout, rbdout, as LS-DYNA writes them).
  if (LooksLikeBinout(path)) return "binout";
  {
    const std::string name = Lower(path.filename().string());
    if (name.rfind("binout", 0) == 0) return "binout";  // its header is checked on reading
    if (name.rfind("nodout", 0) == 0) return "nodout";
    if (name.rfind("rbdout", 0) == 0) return "rbdout";
  }
  if (ext == ".csv" || ext == ".txt") {
    const std::string sniffed = SniffCsv(path);
    if (!sniffed.empty()) return sniffed;
    throw Error(path.string(), 0,
                "cannot tell what this CSV holds (no segment, point or time_<unit> column); a "
                "CSV of another tool needs a mapping file (map:)");
  }
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  throw Error(path.string(), 0,
              "unknown kind of file '" + path.extension().string() + "' (formats: " + list +
                  "; give format: to choose)");
}

Run ReadRunFile(const fs::path& path, const RunFileOptions& options) {
  const std::string format = RunFormatOf(path, options);
  if (format == "csv-map") {
    if (!options.map)
      throw Error(path.string(), 0,
                  "format csv-map needs a mapping file (map: in a scene, --map on the command "
                  "line)");
    return ReadMappedCsv(path, *options.map);
  }
  if (options.map)
    throw Error(path.string(), 0,
                "a mapping file (" + options.map->string() +
                    ") is for a CSV of another tool (format csv-map), not format " + format);
  if (format == "run") return ReadRunFolder(path);
  if (format == "poses") return RunOfPoses(ReadPoseCsv(path), path);
  if (format == "iso-mme") {
    IsoMmeOptions iso;
    auto one = [](const char* what, const std::string& v) -> std::optional<char> {
      if (v.empty()) return std::nullopt;
      if (v.size() != 1 || !std::isalnum(static_cast<unsigned char>(v[0])))
        throw Error(std::string(what) + " needs one character of the ISO/TS 13499 code, got '" + v +
                    "'");
      return static_cast<char>(std::toupper(static_cast<unsigned char>(v[0])));
    };
    iso.object = one("object", options.object);
    iso.position = one("seat", options.seat);
    return ReadIsoMme(path, iso);
  }
  if (format == "c3d") return ReadC3d(path);
  if (format == "trc") return ReadTrc(path);
  if (format == "osim") return RunFromModelDefaults(ReadOsimModel(path));
  if (format == "nodout" || format == "rbdout" || format == "binout") {
    if (!options.units) ThrowLsDynaUnitsMissing(path.string());
    if (format == "binout") return LsDynaRun(ReadBinout(path), *options.units, path.string());
    const std::string text = ReadTextFile(path.string());
    LsDynaHistory h =
        format == "nodout" ? ParseNodout(text, path.string()) : ParseRbdout(text, path.string());
    return LsDynaRun(std::move(h), *options.units, path.string());
  }
  if (format == "opensim") {
    const StorageTable table = ReadStorage(path);
    if (options.model) {
      const OsimModel model = ReadOsimModel(*options.model);
      return RunFromStorage(table, &model);
    }
    return RunFromStorage(table, nullptr);
  }
  Run run;
  run.source = path.string();
  run.title = path.stem().string();
  if (format == "channels") {
    run.channels = ReadChannelsCsv(path).channels;
  } else if (format == "points") {
    run.points = ReadPointsCsv(path);
  }
  return run;
}

void AddRunFiles(const Run& run, OutputSet* files, const RunFolderUnits& units) {
  if (!run.poses.segments.empty()) files->Add("poses.csv", FormatPoseCsv(run.poses, units.poses));
  if (run.sled) {
    PoseTrack sled;
    sled.order = {"sled"};
    sled.segments["sled"] = *run.sled;
    files->Add("sled.csv", FormatPoseCsv(sled, units.poses));
  }
  // One file per time base, in the order the channels first use them.
  std::vector<std::vector<Channel>> groups;
  for (const Channel& c : run.channels) {
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const auto& g) { return g.front().time == c.time; });
    if (it == groups.end()) {
      groups.push_back({c});
    } else {
      it->push_back(c);
    }
  }
  for (std::size_t i = 0; i < groups.size(); ++i)
    files->Add(i == 0 ? "channels.csv" : "channels-" + std::to_string(i + 1) + ".csv",
               FormatChannelsCsv(groups[i], units.channels));
  if (!run.points.empty()) files->Add("points.csv", FormatPointsCsv(run.points, units.points));
  if (!run.events.empty()) files->Add("events.csv", FormatEventsCsv(run.events));
}

Run ReadRunFolder(const fs::path& dir) {
  Run run;
  run.source = dir.string();
  run.title = fs::absolute(dir).lexically_normal().filename().string();
  if (run.title.empty())
    run.title = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  std::error_code ec;
  bool any = false;
  const auto has = [&](const char* name) { return fs::exists(dir / name, ec); };
  if (has("poses.csv")) {
    run.poses = ReadPoseCsv(dir / "poses.csv");
    any = true;
  }
  if (has("sled.csv")) {
    run.sled = ReadSledCsv(dir / "sled.csv");
    any = true;
  }
  for (int i = 1;; ++i) {
    const fs::path file =
        dir / (i == 1 ? "channels.csv" : "channels-" + std::to_string(i) + ".csv");
    if (!fs::exists(file, ec)) break;
    for (Channel& c : ReadChannelsCsv(file).channels) run.channels.push_back(std::move(c));
    any = true;
  }
  if (has("points.csv")) {
    run.points = ReadPointsCsv(dir / "points.csv");
    any = true;
  }
  if (has("events.csv")) {
    run.events =
        ParseEventsCsv(ReadTextFile((dir / "events.csv").string()), (dir / "events.csv").string());
    any = true;
  }
  if (!any)
    throw Error(dir.string(), 0,
                "not a run folder (none of poses.csv, sled.csv, channels.csv, points.csv, "
                "events.csv is there)");
  return run;
}

std::string FormatEventsCsv(const std::vector<Event>& events) {
  std::string out = "event,time_s,end_s,detail,value,unit\n";
  for (const Event& e : events) {
    out += CsvField(e.name) + "," + Num(e.time) + "," + (e.end ? Num(*e.end) : "") + "," +
           CsvField(e.detail) + "," + (e.value ? Num(*e.value) : "") + "," +
           (e.value ? CsvField(std::string(SiUnit(e.quantity))) : "") + "\n";
  }
  return out;
}

std::vector<Event> ParseEventsCsv(std::string_view text, const std::string& file) {
  std::vector<Event> events;
  bool header = false;
  ForEachCsvRow(text, file, [&](int line, const std::vector<std::string_view>& f) {
    if (!header) {
      const std::vector<std::string_view> expected = {"event",  "time_s", "end_s",
                                                      "detail", "value",  "unit"};
      if (f.size() != expected.size() || !std::equal(f.begin(), f.end(), expected.begin()))
        throw Error(file, line, "expected the header event,time_s,end_s,detail,value,unit");
      header = true;
      return;
    }
    if (f.size() != 6)
      throw Error(file, line, "expected 6 fields, found " + std::to_string(f.size()));
    Event e;
    e.name = std::string(f[0]);
    if (e.name.empty()) throw Error(file, line, "empty event name");
    const auto number = [&](std::string_view s, const char* what) {
      const auto v = ParseDouble(s);
      if (!v || !std::isfinite(*v))
        throw Error(file, line, std::string(what) + " is not a number: '" + std::string(s) + "'");
      return *v;
    };
    e.time = number(f[1], "time_s");
    if (!f[2].empty()) e.end = number(f[2], "end_s");
    if (e.end && *e.end < e.time) throw Error(file, line, "end_s is before time_s");
    e.detail = std::string(f[3]);
    if (!f[4].empty()) {
      e.value = number(f[4], "value");
      const auto unit = ParseUnit(f[5]);
      if (!unit) throw Error(file, line, "unknown unit '" + std::string(f[5]) + "'");
      e.quantity = unit->quantity;
      *e.value *= unit->to_si;
    }
    events.push_back(std::move(e));
  });
  if (!header) throw Error(file, 0, "empty file (expected event,time_s,end_s,detail,value,unit)");
  return events;
}

}  // namespace crashreel
