#include "io/trc.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "io/text.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel {

namespace {

struct Line {
  int number;
  std::string_view text;
};

std::vector<Line> Lines(std::string_view text) {
  std::vector<Line> lines;
  int number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find_first_of("\r\n", pos);
    if (end == std::string_view::npos) end = text.size();
    lines.push_back({++number, text.substr(pos, end - pos)});
    if (end == text.size()) break;
    pos = end + 1;
    if (text[end] == '\r' && pos < text.size() && text[pos] == '\n') ++pos;
  }
  return lines;
}

[[noreturn]] void Fail(const std::string& file, int line, const std::string& message) {
  throw Error(file, line, message);
}

// Tab-separated cells, or blank-separated when the line has no tab.
std::vector<std::string_view> Cells(std::string_view line) {
  if (line.find('\t') != std::string_view::npos) {
    auto cells = Split(line, '\t');
    for (auto& c : cells) c = Trim(c);
    return cells;
  }
  std::vector<std::string_view> cells;
  std::size_t pos = 0;
  while (true) {
    pos = line.find_first_not_of(' ', pos);
    if (pos == std::string_view::npos) return cells;
    const std::size_t end = std::min(line.find(' ', pos), line.size());
    cells.push_back(line.substr(pos, end - pos));
    pos = end;
  }
}

bool IsNanCell(std::string_view s) {
  return s.size() == 3 && std::tolower(static_cast<unsigned char>(s[0])) == 'n' &&
         std::tolower(static_cast<unsigned char>(s[1])) == 'a' &&
         std::tolower(static_cast<unsigned char>(s[2])) == 'n';
}

std::string Quote(std::string_view s) { return "'" + std::string(s) + "'"; }

}  // namespace

TrcFile ParseTrc(std::string_view text, const std::string& file) {
  TrcFile result;
  Run& run = result.run;
  run.source = file;
  run.title = std::filesystem::path(file).stem().string();
  const std::vector<Line> lines = Lines(text);
  if (lines.empty() || Trim(lines[0].text).empty())
    Fail(file, 0, "empty file (expected a TRC file)");
  if (Trim(lines[0].text).substr(0, 12) != "PathFileType")
    Fail(file, 1,
         "not a TRC file: line 1 should start with PathFileType, found " +
             Quote(Trim(lines[0].text).substr(0, 40)));
  if (lines.size() < 5)
    Fail(file, static_cast<int>(lines.size()),
         "the file ends inside the header (a TRC header has 5 lines: PathFileType, keys, "
         "values, labels, X/Y/Z)");
  const auto keys = Cells(lines[1].text);
  const auto values = Cells(lines[2].text);
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (keys[k].empty()) continue;
    if (k >= values.size() || values[k].empty())
      Fail(file, 3,
           "no value for " + std::string(keys[k]) + " (line 2 names it in column " +
               std::to_string(k + 1) + ")");
    result.header[std::string(keys[k])] = std::string(values[k]);
  }
  auto key = [&](const char* name) -> const std::string& {
    const auto it = result.header.find(name);
    if (it == result.header.end())
      Fail(file, 2,
           std::string("missing key ") + name +
               " (line 2 lists DataRate, CameraRate, NumFrames, NumMarkers, Units...)");
    return it->second;
  };
  const auto rate = ParseDouble(key("DataRate"));
  if (!rate || !(*rate > 0) || !std::isfinite(*rate))
    Fail(file, 3, "DataRate must be a positive number, got " + Quote(key("DataRate")));
  result.data_rate = *rate;
  auto count = [&](const char* name) {
    const auto v = ParseDouble(key(name));
    if (!v || *v < 0 || *v != std::floor(*v) || *v > 1e9)
      Fail(file, 3, std::string(name) + " must be a whole number, got " + Quote(key(name)));
    return static_cast<std::size_t>(*v);
  };
  result.declared_frames = count("NumFrames");
  const std::size_t declared_markers = count("NumMarkers");
  result.units = key("Units");
  const auto metres = LengthToMetres(result.units);
  if (!metres)
    Fail(file, 3,
         "Units " + Quote(result.units) + " is not a length unit (" +
             std::string(LengthUnitNames()) + ")");

  const auto label_cells = Cells(lines[3].text);
  if (label_cells.size() < 2 || label_cells[0] != "Frame#" || label_cells[1] != "Time")
    Fail(file, 4, "expected the label line: Frame#, Time, then one label per marker");
  std::vector<std::string> labels;
  for (std::size_t k = 2; k < label_cells.size(); ++k)
    if (!label_cells[k].empty()) labels.emplace_back(label_cells[k]);
  if (labels.size() != declared_markers)
    Fail(file, 4,
         "NumMarkers is " + std::to_string(declared_markers) + " but line 4 labels " +
             std::to_string(labels.size()) + " markers");
  std::set<std::string_view> seen;
  for (const std::string& label : labels)
    if (!seen.insert(label).second) Fail(file, 4, "marker label " + Quote(label) + " repeats");

  const std::size_t markers = labels.size();
  const std::size_t cells_per_row = 2 + 3 * markers;
  std::vector<double> times;
  std::vector<PointPositions> positions(markers);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int previous_line = 0;
  for (std::size_t l = 4; l < lines.size(); ++l) {
    const Line& line = lines[l];
    if (Trim(line.text).empty()) continue;
    const auto cells = Cells(line.text);
    if (cells.size() > cells_per_row)
      for (std::size_t k = cells_per_row; k < cells.size(); ++k)
        if (!cells[k].empty())
          Fail(file, line.number,
               std::to_string(cells.size()) + " cells, expected " + std::to_string(cells_per_row) +
                   " (Frame#, Time, X Y Z of " + std::to_string(markers) + " markers)");
    // Line 5 is the X1 Y1 Z1 line: its first two cells are blank and the others are names.
    if (l == 4 && (cells.empty() || cells[0].empty() || !ParseDouble(cells[0]))) continue;
    const auto frame = cells.empty() ? std::nullopt : ParseDouble(cells[0]);
    if (!frame)
      Fail(file, line.number, "Frame# is not a number: " + Quote(cells.empty() ? "" : cells[0]));
    const auto t = cells.size() > 1 ? ParseDouble(cells[1]) : std::nullopt;
    if (!t || !std::isfinite(*t))
      Fail(file, line.number, "Time is not a number: " + Quote(cells.size() > 1 ? cells[1] : ""));
    if (!times.empty() && !(*t > times.back())) {
      char buffer[96];
      std::snprintf(buffer, sizeof buffer, "time must increase: %.9g does not follow %.9g (line ",
                    *t, times.back());
      Fail(file, line.number, buffer + std::to_string(previous_line) + ")");
    }
    times.push_back(*t);
    previous_line = line.number;
    for (std::size_t m = 0; m < markers; ++m) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      bool gap = false;
      for (std::size_t a = 0; a < 3; ++a) {
        const std::size_t c = 2 + 3 * m + a;
        const std::string_view cell = c < cells.size() ? cells[c] : std::string_view();
        if (cell.empty() || IsNanCell(cell)) {
          gap = true;
          continue;
        }
        const auto v = ParseDouble(cell);
        if (!v || !std::isfinite(*v))
          Fail(file, line.number, labels[m] + " " + "XYZ"[a] + " is not a number: " + Quote(cell));
        p[static_cast<Eigen::Index>(a)] = *v * *metres;
      }
      positions[m].push_back(gap ? Eigen::Vector3d(nan, nan, nan) : p);
    }
  }
  if (times.empty()) Fail(file, static_cast<int>(lines.size()), "no data rows after the header");
  if (times.size() != result.declared_frames)
    run.warnings.push_back(file + ": NumFrames is " + std::to_string(result.declared_frames) +
                           " but the file has " + std::to_string(times.size()) +
                           " rows; all rows are read");
  const auto time = TimeBase::Of(std::move(times));
  run.points.resize(markers);
  for (std::size_t m = 0; m < markers; ++m) {
    run.points[m].name = labels[m];
    run.points[m].source = file + " marker " + std::to_string(m + 1);
    run.points[m].time = time;
    run.points[m].positions = std::move(positions[m]);
  }
  return result;
}

TrcFile ReadTrcFile(const std::filesystem::path& path) {
  return ParseTrc(ReadTextFile(path.string()), path.string());
}

Run ReadTrc(const std::filesystem::path& path) { return std::move(ReadTrcFile(path).run); }

std::string FormatTrc(const std::vector<PointTrack>& points, const std::string& units, int digits) {
  const auto metres = LengthToMetres(units);
  if (!metres)
    throw Error("TRC: units '" + units + "' are not one of " + std::string(LengthUnitNames()));
  if (points.empty() || !points[0].time) throw Error("TRC: no points to write");
  const TimeBase& time = *points[0].time;
  for (const PointTrack& p : points)
    if (!p.time || p.time->times != time.times || p.positions.size() != time.times.size())
      throw Error("TRC: point " + p.name + " does not share the first point's times");
  const double rate = time.interval > 0 ? 1 / time.interval : 0;
  char number[64];
  auto num = [&](double v) {
    std::snprintf(number, sizeof number, "%.*g", digits, v == 0 ? 0.0 : v);  // no "-0"
    return std::string(number);
  };
  std::string out = "PathFileType\t4\t(X/Y/Z)\tcrashreel.trc\n";
  out +=
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame"
      "\tOrigNumFrames\n";
  const std::string n = std::to_string(time.times.size());
  out += num(rate) + "\t" + num(rate) + "\t" + n + "\t" + std::to_string(points.size()) + "\t" +
         units + "\t" + num(rate) + "\t1\t" + n + "\n";
  out += "Frame#\tTime";
  for (const PointTrack& p : points) out += "\t" + p.name + "\t\t";
  out += "\n\t";
  for (std::size_t m = 1; m <= points.size(); ++m) {
    const std::string k = std::to_string(m);
    out += "\tX" + k + "\tY" + k + "\tZ" + k;
  }
  out += "\n\n";
  for (std::size_t f = 0; f < time.times.size(); ++f) {
    out += std::to_string(f + 1) + "\t" + num(time.times[f]);
    for (const PointTrack& p : points) {
      const Eigen::Vector3d& v = p.positions[f];
      for (int a = 0; a < 3; ++a) out += "\t" + (v.allFinite() ? num(v[a] / *metres) : "");
    }
    out += "\n";
  }
  return out;
}

}  // namespace crashreel
