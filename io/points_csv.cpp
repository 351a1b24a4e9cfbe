#include "io/points_csv.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>

#include "io/text.hpp"
#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel {
namespace {

enum Field { kTime, kPoint, kX, kY, kZ, kFieldCount };
constexpr std::array<std::string_view, kFieldCount> kNames = {"time", "point", "x", "y", "z"};
constexpr std::string_view kExpected = "time_<s|ms>, point, x_/y_/z_<m|mm|cm|in|ft>";

struct Column {
  Field field;
  std::string name;
  double scale = 1;
};

Column ParseColumn(std::string_view raw, const std::string& file, int line) {
  const std::string name(Trim(raw));
  if (name == "point") return {kPoint, name, 1};
  const auto underscore = name.rfind('_');
  const std::string base = underscore == std::string::npos ? name : name.substr(0, underscore);
  const std::string unit = underscore == std::string::npos ? "" : name.substr(underscore + 1);
  for (int f : {kTime, kX, kY, kZ}) {
    if (base != kNames[f]) continue;
    const auto scale = f == kTime ? TimeToSeconds(unit) : LengthToMetres(unit);
    const std::string_view names = f == kTime ? TimeUnitNames() : LengthUnitNames();
    if (!scale)
      throw Error(file, line,
                  "column '" + name +
                      "': " + (unit.empty() ? "no unit" : "unknown unit '" + unit + "'") +
                      " (use " + base + "_<" + std::string(names) + ">)");
    return {static_cast<Field>(f), name, *scale};
  }
  if (name.empty()) throw Error(file, line, "empty column name in the header");
  throw Error(file, line,
              "unknown column '" + name + "' (expected " + std::string(kExpected) + ")");
}

struct Building {
  std::vector<double> times;
  PointPositions positions;
  int last_line = 0;
};

}  // namespace

std::vector<PointTrack> ParsePointsCsv(std::string_view text, const std::string& file) {
  std::vector<Column> columns;
  std::array<int, kFieldCount> column_of;
  column_of.fill(-1);
  std::vector<std::string> order;
  std::map<std::string, Building> building;
  bool have_header = false;
  ForEachCsvRow(text, file, [&](int line, const std::vector<std::string_view>& fields) {
    if (!have_header) {
      for (const auto f : fields) {
        Column c = ParseColumn(f, file, line);
        if (column_of[c.field] >= 0)
          throw Error(
              file, line,
              "column '" + c.name + "' repeats column '" + columns[column_of[c.field]].name + "'");
        column_of[c.field] = static_cast<int>(columns.size());
        columns.push_back(std::move(c));
      }
      for (int f = 0; f < kFieldCount; ++f)
        if (column_of[f] < 0)
          throw Error(file, line,
                      "missing column " + std::string(kNames[f]) + " (expected " +
                          std::string(kExpected) + ")");
      have_header = true;
      return;
    }
    if (fields.size() != columns.size())
      throw Error(file, line,
                  "expected " + std::to_string(columns.size()) + " fields, found " +
                      std::to_string(fields.size()));
    std::array<std::optional<double>, kFieldCount> value;
    std::string point;
    int empty_coordinates = 0;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const std::string_view field = fields[c];
      if (columns[c].field == kPoint) {
        if (field.empty()) throw Error(file, line, "empty point name");
        point = std::string(field);
        continue;
      }
      if (field.empty() && columns[c].field != kTime) {
        ++empty_coordinates;
        continue;
      }
      const auto number = ParseDouble(field);
      if (!number)
        throw Error(file, line, columns[c].name + " is not a number: '" + std::string(field) + "'");
      if (!std::isfinite(*number))
        throw Error(file, line, columns[c].name + " is not finite: '" + std::string(field) + "'");
      value[columns[c].field] = *number * columns[c].scale;
    }
    if (empty_coordinates != 0 && empty_coordinates != 3)
      throw Error(file, line,
                  "point '" + point + "': give x, y and z, or leave all three empty for a gap");
    auto [it, inserted] = building.try_emplace(point);
    if (inserted) order.push_back(point);
    Building& b = it->second;
    if (!b.times.empty() && !(*value[kTime] > b.times.back()))
      throw Error(file, line,
                  "times of point '" + point + "' must increase: " +
                      columns[column_of[kTime]].name + " " + std::string(fields[column_of[kTime]]) +
                      " does not follow line " + std::to_string(b.last_line));
    b.last_line = line;
    b.times.push_back(*value[kTime]);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    b.positions.push_back(empty_coordinates ? Eigen::Vector3d(nan, nan, nan)
                                            : Eigen::Vector3d(*value[kX], *value[kY], *value[kZ]));
  });
  if (!have_header)
    throw Error(file, 0, "empty file (expected a header line such as time_s,point,x_mm,y_mm,z_mm)");
  if (order.empty()) throw Error(file, 0, "no point rows after the header");
  // Points sampled at the same instants share one time base.
  std::vector<PointTrack> points;
  std::vector<std::shared_ptr<const TimeBase>> bases;
  for (const std::string& name : order) {
    Building& b = building.at(name);
    std::shared_ptr<const TimeBase> base;
    for (const auto& other : bases)
      if (other->times == b.times) base = other;
    if (!base) bases.push_back(base = TimeBase::Of(std::move(b.times)));
    points.push_back({name, file, base, std::move(b.positions)});
  }
  return points;
}

std::vector<PointTrack> ReadPointsCsv(const std::filesystem::path& path) {
  return ParsePointsCsv(ReadTextFile(path.string()), path.string());
}

std::string FormatPointsCsv(const std::vector<PointTrack>& points, const std::string& length_unit) {
  const auto length = LengthToMetres(length_unit);
  CRASHREEL_ASSERT(length);
  const int decimals = std::max(0, static_cast<int>(std::ceil(std::log10(*length / 1e-7))));
  std::string out =
      "time_s,point,x_" + length_unit + ",y_" + length_unit + ",z_" + length_unit + "\n";
  std::vector<std::size_t> next(points.size(), 0);
  char buffer[160];
  for (;;) {
    double t = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < points.size(); ++i)
      if (next[i] < points[i].time->times.size()) t = std::min(t, points[i].time->times[next[i]]);
    if (std::isinf(t)) break;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const PointTrack& p = points[i];
      if (next[i] >= p.time->times.size() || p.time->times[next[i]] != t) continue;
      const std::size_t k = next[i]++;
      std::snprintf(buffer, sizeof buffer, "%.10g,", t);
      out += buffer + CsvField(p.name);
      if (p.Valid(k)) {
        std::snprintf(buffer, sizeof buffer, ",%.*f,%.*f,%.*f\n", decimals,
                      p.positions[k].x() / *length, decimals, p.positions[k].y() / *length,
                      decimals, p.positions[k].z() / *length);
        out += buffer;
      } else {
        out += ",,,\n";
      }
    }
  }
  return out;
}

}  // namespace crashreel
