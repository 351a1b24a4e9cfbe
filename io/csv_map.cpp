#include "io/csv_map.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "io/internal/yaml_reader.hpp"
#include "io/text.hpp"
#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel {
namespace {

using Column = CsvMap::Column;

// A key's value, or nothing when the key is absent (a default YAML::Node is a null node, and a
// null node tests true).
class Given {
 public:
  // Rebinding, not yaml-cpp's assignment (which writes through to the node held).
  Given& operator=(const YAML::Node& node) {
    node_.emplace(node);
    return *this;
  }
  explicit operator bool() const { return node_.has_value(); }
  operator const YAML::Node&() const { return **this; }
  const YAML::Node& operator*() const {
    static const YAML::Node kAbsent;
    return node_ ? *node_ : kAbsent;
  }

 private:
  std::optional<YAML::Node> node_;
};

std::string Num(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// ---------------------------------------------------------------------------------------------
// The mapping file.

// Every entry of a map whose keys are names (segments, channels, ...), in file order; keys must
// be text and not repeat.
void ForEachNamed(const YamlReader& r, const YAML::Node& map, const std::string& where,
                  const std::function<void(const std::string&, const YAML::Node&)>& handle) {
  if (!map.IsMap()) r.Fail(map, where + " must be a map of name -> entry");
  std::map<std::string, int> seen;
  for (const auto& entry : map) {
    const std::string key = r.Key(entry.first);
    if (key.empty()) r.Fail(entry.first, "an empty name in " + where);
    if (const auto [it, inserted] = seen.try_emplace(key, YamlReader::Line(entry.first)); !inserted)
      r.Fail(entry.first, "'" + key + "' repeats line " + std::to_string(it->second));
    handle(key, entry.second);
  }
}

// A unit of quantity `q` as its factor to SI.
double UnitOf(const YamlReader& r, const YAML::Node& node, const std::string& key, Quantity q) {
  const std::string name = r.String(node, key);
  const auto unit = ParseUnit(name);
  const std::string names = UnitNames(q);
  if (!unit) {
    std::vector<std::string> words;
    for (const auto w : Split(names, ',')) words.emplace_back(Trim(w));
    const std::vector<std::string_view> views(words.begin(), words.end());
    std::string message = key + ": unit '" + name + "' not understood (" +
                          std::string(QuantityName(q)) + " units: " + names + ")";
    std::optional<std::string> near = NearestWord(name, views);
    for (const auto w : views)  // a unit spelled out: "degree" for "deg", "mm/s" ...
      if (!near && w.size() >= 3 && std::string_view(name).starts_with(w)) near = std::string(w);
    if (near) message += " (did you mean '" + *near + "'?)";
    r.Fail(node, message);
  }
  if (unit->quantity != q)
    r.Fail(node, key + ": '" + name + "' is a unit of " +
                     std::string(QuantityName(unit->quantity)) + ", not of " +
                     std::string(QuantityName(q)) + " (use " + names + ")");
  return unit->to_si;
}

// Every unit name of the table, for suggestions on a channel's unit.
std::vector<std::string> AllUnitNames() {
  std::vector<std::string> words;
  for (int q = 0; q <= static_cast<int>(Quantity::kDimensionless); ++q) {
    // Held here: Split's views point into it (a temporary in the range-for would be gone).
    const std::string names = UnitNames(static_cast<Quantity>(q));
    for (const auto w : Split(names, ','))
      if (!Trim(w).empty()) words.emplace_back(Trim(w));
  }
  return words;
}

Column ColumnOf(const YamlReader& r, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) r.Fail(node, key + " must be a column: a header name or a number from 1");
  Column c;
  c.line = YamlReader::Line(node);
  const std::string& s = node.Scalar();
  // A plain (unquoted) whole number is a column number; quote a header name that is a number.
  const bool digits =
      !s.empty() && std::all_of(s.begin(), s.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
  if (node.Tag() == "?" && digits) {
    if (s.size() > 6 || std::stoi(s) < 1)
      r.Fail(node, key + ": column numbers count from 1 (got " + s + ")");
    c.index = std::stoi(s) - 1;
  } else {
    if (s.empty()) r.Fail(node, key + ": an empty column name");
    c.name = s;
  }
  return c;
}

std::vector<Column> ColumnsOf(const YamlReader& r, const YAML::Node& node, const std::string& key,
                              std::size_t n, const std::string& form) {
  if (!node.IsSequence() || node.size() != n)
    r.Fail(node, key + " must be a list of " + std::to_string(n) + " columns " + form);
  std::vector<Column> columns;
  for (std::size_t i = 0; i < n; ++i) columns.push_back(ColumnOf(r, node[i], key));
  return columns;
}

struct Defaults {
  std::optional<double> time, length, angle;
};

double Required(const YamlReader& r, const YAML::Node& node, const std::optional<double>& unit,
                const std::string& what, const std::string& key) {
  if (!unit)
    r.Fail(node, what + " has no " + key + " unit (give unit: here or units: { " + key +
                     ": ... } at the top)");
  return *unit;
}

std::optional<EulerSequence> SequenceOf(const YamlReader& r, const YAML::Node& node,
                                        const YAML::Node* kind) {
  const std::string name = r.String(node, "sequence");
  std::string spelled = name;
  if (name == "bryant") spelled = "xyz";
  std::optional<EulerSequence> s;
  if (kind) {
    const bool intrinsic = r.OneOf(*kind, "kind", {"intrinsic", "extrinsic"}) == "intrinsic";
    const bool one_case =
        std::all_of(spelled.begin(), spelled.end(), [](char c) { return c >= 'x' && c <= 'z'; }) ||
        std::all_of(spelled.begin(), spelled.end(), [](char c) { return c >= 'X' && c <= 'Z'; });
    if (one_case) s = ParseEulerSequence(Lower(spelled));
    if (s) s->intrinsic = intrinsic;
  } else {
    s = ParseEulerSequence(spelled);
  }
  if (!s) {
    std::vector<std::string_view> names(EulerSequenceNames().begin(), EulerSequenceNames().end());
    std::string message = "unknown Euler sequence '" + name +
                          "' (the 12: " + YamlReader::Join(names) +
                          "; lower case intrinsic, upper case extrinsic, e.g. ZYX; or sequence: "
                          "zyx, kind: extrinsic)";
    if (const auto near = NearestWord(Lower(name), names))
      message += " (did you mean '" + *near + "'?)";
    r.Fail(node, message);
  }
  return s;
}

CsvMap::Pose PoseOf(const YamlReader& r, const YAML::Node& node, const std::string& where,
                    const Defaults& units) {
  CsvMap::Pose pose;
  pose.line = YamlReader::Line(node);
  bool have_position = false;
  std::vector<std::string> orientations;
  Given of_node;
  r.ForEach(
      node, where, {"position", "euler", "quaternion", "matrix", "rotation", "of"},
      [&](const std::string& key, const YAML::Node& v) {
        if (key == "position") {
          have_position = true;
          std::optional<double> unit = units.length;
          if (v.IsMap()) {
            Given columns;
            r.ForEach(v, where + ".position", {"columns", "unit"},
                      [&](const std::string& k, const YAML::Node& w) {
                        if (k == "columns") columns = w;
                        if (k == "unit") unit = UnitOf(r, w, "unit", Quantity::kLength);
                      });
            if (!columns) r.Fail(v, where + ".position needs columns: [x, y, z]");
            pose.position = ColumnsOf(r, columns, "position", 3, "[x, y, z]");
          } else {
            pose.position = ColumnsOf(r, v, "position", 3, "[x, y, z]");
          }
          pose.length_to_m = Required(r, v, unit, where + ".position", "length");
        } else if (key == "of") {
          of_node = v;
        } else if (key == "rotation") {
          orientations.push_back(key);
          if (r.String(v, "rotation") != "none")
            r.Fail(v,
                   "rotation: takes only none (position only); for angles give euler:, "
                   "quaternion: or matrix:");
          pose.rotation = CsvMap::RotationKind::kNone;
        } else if (key == "euler") {
          orientations.push_back(key);
          pose.rotation = CsvMap::RotationKind::kEuler;
          Given columns, sequence, kind;
          std::optional<double> unit = units.angle;
          r.ForEach(v, where + ".euler", {"columns", "sequence", "kind", "unit"},
                    [&](const std::string& k, const YAML::Node& w) {
                      if (k == "columns") columns = w;
                      if (k == "sequence") sequence = w;
                      if (k == "kind") kind = w;
                      if (k == "unit") unit = UnitOf(r, w, "unit", Quantity::kAngle);
                    });
          if (!columns) r.Fail(v, where + ".euler needs columns: [a1, a2, a3]");
          if (!sequence)
            r.Fail(v, where + ".euler needs sequence: (one of the 12, e.g. ZYX or xyz)");
          pose.rotation_columns = ColumnsOf(r, columns, "euler.columns", 3, "[a1, a2, a3]");
          pose.sequence = *SequenceOf(r, sequence, kind ? &*kind : nullptr);
          pose.angle_to_rad = Required(r, v, unit, where + ".euler", "angle");
        } else {  // quaternion or matrix
          orientations.push_back(key);
          const bool quaternion = key == "quaternion";
          pose.rotation =
              quaternion ? CsvMap::RotationKind::kQuaternion : CsvMap::RotationKind::kMatrix;
          Given columns, order, maps;
          r.ForEach(v, where + "." + key, {"columns", "order", "maps", "tolerance"},
                    [&](const std::string& k, const YAML::Node& w) {
                      if (k == "columns") columns = w;
                      if (k == "order") order = w;
                      if (k == "maps") maps = w;
                      if (k == "tolerance") pose.tolerance = r.Within(w, k, 1e-12, 0.5);
                    });
          if (!columns) r.Fail(v, where + "." + key + " needs columns:");
          pose.rotation_columns =
              quaternion ? ColumnsOf(r, columns, "quaternion.columns", 4, "[w, x, y, z]")
                         : ColumnsOf(r, columns, "matrix.columns", 9,
                                     "[r11, r12, r13, r21, r22, r23, r31, r32, r33]");
          if (!order)
            r.Fail(v, where + "." + key +
                          (quaternion ? " needs order: wxyz (w first) or xyzw (w last)"
                                      : " needs order: row-major or column-major"));
          if (quaternion)
            pose.w_first = r.OneOf(order, "order", {"wxyz", "xyzw"}) == "wxyz";
          else
            pose.row_major = r.OneOf(order, "order", {"row-major", "column-major"}) == "row-major";
          if (!quaternion && !maps)
            r.Fail(v, where +
                          ".matrix needs maps: local-to-global (p = R p_local) or "
                          "global-to-local (rows are the local axes: direction cosines)");
          if (maps)
            pose.global_to_local =
                r.OneOf(maps, "maps", {"local-to-global", "global-to-local"}) == "global-to-local";
        }
      });
  if (!have_position) r.Fail(node, where + " needs position: [x, y, z] (columns)");
  if (orientations.empty())
    r.Fail(node, where +
                     " needs its orientation: euler:, quaternion: or matrix: (or rotation: none "
                     "for a position only)");
  if (orientations.size() > 1)
    r.Fail(node, where + ": give one orientation, not both " + orientations[0] + " and " +
                     orientations[1]);
  if (of_node) pose.of = r.Vector<3>(of_node, "of", "[x, y, z]") * pose.length_to_m;
  return pose;
}

Eigen::Matrix3d AxesOf(const YamlReader& r, const YAML::Node& node) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  if (node.IsSequence()) {
    if (node.size() != 3) r.Fail(node, "axes as a matrix must be three rows of three numbers");
    for (int i = 0; i < 3; ++i)
      a.row(i) =
          r.Vector<3>(node[static_cast<std::size_t>(i)], "axes row", "[a, b, c]").transpose();
    const double off = (a.transpose() * a - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (off > 1e-6)
      r.Fail(node, "axes is not an orthonormal matrix: A^T A differs from the identity by " +
                       Num(off) + " (largest entry)");
    if (a.determinant() < 0)
      r.Fail(node,
             "axes makes a left-handed frame (determinant -1): crashreel's frames and "
             "rotations are right-handed");
    return a;
  }
  static const std::pair<std::string_view, Eigen::Vector3d> kWords[] = {
      {"forward", {1, 0, 0}}, {"backward", {-1, 0, 0}}, {"right", {0, 1, 0}},
      {"left", {0, -1, 0}},   {"down", {0, 0, 1}},      {"up", {0, 0, -1}}};
  std::vector<std::string_view> words;
  for (const auto& w : kWords) words.push_back(w.first);
  bool have[3] = {false, false, false};
  std::string spelled;
  r.ForEach(node, "axes", {"x", "y", "z"}, [&](const std::string& key, const YAML::Node& v) {
    const int c = key[0] - 'x';
    const std::string word = r.OneOf(v, "axes." + key, words);
    for (const auto& w : kWords)
      if (w.first == word) a.col(c) = w.second;
    have[c] = true;
    spelled += (spelled.empty() ? "" : ", ") + key + ": " + word;
  });
  if (!have[0] || !have[1] || !have[2])
    r.Fail(node, "axes needs all of x, y and z (e.g. { x: forward, y: left, z: up })");
  if (std::abs(a.determinant()) < 0.5)
    r.Fail(node, "axes " + spelled + " name the same direction twice");
  if (a.determinant() < 0)
    r.Fail(node, "axes " + spelled +
                     " make a left-handed frame: crashreel's frames and rotations are "
                     "right-handed (flip one axis)");
  return a;
}

CsvMap ParseMap(const YamlReader& r) {
  const YAML::Node& root = r.root();
  CsvMap map;
  map.file = r.name();
  std::map<std::string, YAML::Node> top;
  r.ForEach(root, "the mapping file",
            {"title", "csv", "units", "axes", "origin", "frame", "time", "layout", "segments",
             "segment_column", "names", "pose", "channels", "points"},
            [&](const std::string& key, const YAML::Node& v) { top[key] = v; });
  const auto get = [&](const char* key) -> const YAML::Node* {
    const auto it = top.find(key);
    return it == top.end() ? nullptr : &it->second;
  };

  Defaults units;
  if (const auto* n = get("units"))
    r.ForEach(*n, "units", {"time", "length", "angle"},
              [&](const std::string& key, const YAML::Node& v) {
                if (key == "time") units.time = UnitOf(r, v, "units.time", Quantity::kTime);
                if (key == "length") units.length = UnitOf(r, v, "units.length", Quantity::kLength);
                if (key == "angle") units.angle = UnitOf(r, v, "units.angle", Quantity::kAngle);
              });
  if (const auto* n = get("title")) map.title = r.String(*n, "title");

  if (const auto* n = get("csv")) {
    std::optional<int> last_header;
    Given data, decimal;
    r.ForEach(*n, "csv", {"delimiter", "decimal", "comment", "header", "data"},
              [&](const std::string& key, const YAML::Node& v) {
                if (key == "delimiter") {
                  map.delimiter = r.Choice<char>(
                      v, "delimiter",
                      {{"comma", ','}, {"semicolon", ';'}, {"tab", '\t'}, {"whitespace", ' '}});
                } else if (key == "decimal") {
                  decimal = v;
                  map.decimal = r.Choice<char>(v, "decimal", {{"point", '.'}, {"comma", ','}});
                } else if (key == "comment") {
                  const std::string c = r.String(v, "comment");
                  if (c.size() > 1)
                    r.Fail(v, "comment must be one character (or \"\" for none), got '" + c + "'");
                  map.comment = c.empty() ? '\0' : c[0];
                } else if (key == "header") {
                  if (v.IsScalar() && v.Scalar() == "none") {
                    map.header_none = true;
                  } else if (v.IsSequence()) {
                    if (v.size() == 0) r.Fail(v, "header: an empty list (give lines, or none)");
                    for (std::size_t i = 0; i < v.size(); ++i) {
                      const int line = r.Integer(v[i], "header line", 1, 1 << 30);
                      if (!map.header_lines.empty() && line <= map.header_lines.back())
                        r.Fail(v[i], "header lines must increase");
                      map.header_lines.push_back(line);
                    }
                  } else {
                    if (v.IsScalar() && !ParseDouble(v.Scalar()))
                      r.Fail(v, "header must be a line number (from 1), a list of them, or none");
                    map.header_lines.push_back(r.Integer(v, "header", 1, 1 << 30));
                  }
                  if (!map.header_lines.empty()) last_header = map.header_lines.back();
                } else if (key == "data") {
                  data = v;
                  map.data_line = r.Integer(v, "data", 1, 1 << 30);
                }
              });
    if (data && last_header && map.data_line <= *last_header)
      r.Fail(data, "data (line " + std::to_string(map.data_line) +
                       ") must come after the header (line " + std::to_string(*last_header) + ")");
    if (decimal && map.decimal == ',' && map.delimiter == ',')
      r.Fail(decimal, "decimal: comma needs another delimiter (semicolon, tab or whitespace)");
  }

  if (const auto* n = get("axes")) map.axes = AxesOf(r, *n);
  if (const auto* n = get("origin")) {
    const Eigen::Vector3d o = r.Vector<3>(*n, "origin", "[x, y, z]");
    if (!o.isZero() && !units.length)
      r.Fail(*n, "origin has no length unit (give units: { length: ... })");
    map.origin = o * units.length.value_or(1);
  }
  if (const auto* n = get("frame"))
    map.ground = r.OneOf(*n, "frame", {"sled", "ground"}) == "ground";

  const YAML::Node* time = get("time");
  if (!time) r.Fail(root, "the mapping file needs time: { column: ..., unit: s|ms }");
  {
    std::optional<double> unit = units.time;
    if (time->IsMap()) {
      Given column;
      r.ForEach(*time, "time", {"column", "unit"},
                [&](const std::string& key, const YAML::Node& v) {
                  if (key == "column") column = v;
                  if (key == "unit") unit = UnitOf(r, v, "time.unit", Quantity::kTime);
                });
      if (!column) r.Fail(*time, "time needs column:");
      map.time = ColumnOf(r, column, "time.column");
    } else {
      map.time = ColumnOf(r, *time, "time");
    }
    map.time_to_s = Required(r, *time, unit, "time", "time");
  }

  if (const auto* n = get("layout"))
    map.long_form = r.OneOf(*n, "layout", {"wide", "long"}) == "long";
  const auto only = [&](const char* key, bool long_form) {
    if (const auto* n = get(key); n && map.long_form != long_form)
      r.Fail(*n, std::string(key) + " is for layout: " + (long_form ? "long" : "wide") +
                     " (this map's layout is " + (map.long_form ? "long" : "wide") + ")");
  };
  only("segments", false);
  only("segment_column", true);
  only("names", true);
  only("pose", true);
  std::set<std::string> segment_names;
  if (map.long_form) {
    const auto* column = get("segment_column");
    if (!column)
      r.Fail(root, "layout: long needs segment_column: (the column naming each row's segment)");
    map.segment_column = ColumnOf(r, *column, "segment_column");
    const auto* pose = get("pose");
    if (!pose)
      r.Fail(root, "layout: long needs pose: { position: [...], euler|quaternion|matrix }");
    map.pose = PoseOf(r, *pose, "pose", units);
    if (const auto* names = get("names")) {
      map.names_line = YamlReader::Line(*names);
      ForEachNamed(r, *names, "names", [&](const std::string& source, const YAML::Node& v) {
        const std::string target = r.String(v, "names." + source);
        if (target.empty()) r.Fail(v, "names." + source + ": an empty segment name");
        if (!segment_names.insert(target).second)
          r.Fail(v, "two source names map to segment '" + target + "'");
        map.names.emplace_back(source, target);
      });
    }
  } else if (const auto* segments = get("segments")) {
    ForEachNamed(r, *segments, "segments", [&](const std::string& name, const YAML::Node& v) {
      map.segments.push_back({name, PoseOf(r, v, "segments." + name, units)});
    });
  }

  if (const auto* channels = get("channels")) {
    const std::vector<std::string> all = AllUnitNames();
    const std::vector<std::string_view> all_views(all.begin(), all.end());
    ForEachNamed(r, *channels, "channels", [&](const std::string& name, const YAML::Node& v) {
      CsvMap::ChannelSpec c;
      c.name = name;
      c.line = YamlReader::Line(v);
      const std::string where = "channels." + name;
      Given column, unit, scale, rows;
      r.ForEach(v, where, {"column", "unit", "scale", "cfc", "code", "description", "rows"},
                [&](const std::string& key, const YAML::Node& w) {
                  if (key == "column") column = w;
                  if (key == "unit") unit = w;
                  if (key == "scale") scale = w;
                  if (key == "cfc") c.cfc = r.Integer(w, "cfc", -1, 100000);
                  if (key == "code") c.code = r.String(w, "code");
                  if (key == "description") c.description = r.String(w, "description");
                  if (key == "rows") rows = w;
                });
      if (!column) r.Fail(v, where + " needs column:");
      if (!unit) r.Fail(v, where + " needs unit: (g, mps2, N, lbf, Nm, deg, 1, ...)");
      c.column = ColumnOf(r, column, where + ".column");
      c.unit = r.String(unit, "unit");
      const auto u = ParseUnit(c.unit);
      if (!u) {
        std::string message = where + ": unit '" + c.unit + "' not understood";
        if (const auto near = NearestWord(c.unit, all_views))
          message += " (did you mean '" + *near + "'?)";
        else
          message += " (units: " + YamlReader::Join(all_views) + ")";
        r.Fail(unit, message);
      }
      c.quantity = u->quantity;
      c.to_si = u->to_si * (scale ? r.Number(scale, "scale") : 1.0);
      if (scale && r.Number(scale, "scale") == 0) r.Fail(scale, "scale must not be 0");
      if (rows) {
        if (!map.long_form) r.Fail(rows, "rows: is for layout: long");
        c.rows = r.String(rows, "rows");
      } else if (map.long_form) {
        r.Fail(v, where + ": with layout: long give rows: (the source name of its rows)");
      }
      map.channels.push_back(std::move(c));
    });
  }
  if (const auto* points = get("points")) {
    ForEachNamed(r, *points, "points", [&](const std::string& name, const YAML::Node& v) {
      CsvMap::PointSpec p;
      p.name = name;
      p.line = YamlReader::Line(v);
      const std::string where = "points." + name;
      Given columns, rows;
      std::optional<double> unit = units.length;
      r.ForEach(v, where, {"columns", "unit", "rows"},
                [&](const std::string& key, const YAML::Node& w) {
                  if (key == "columns") columns = w;
                  if (key == "unit") unit = UnitOf(r, w, "unit", Quantity::kLength);
                  if (key == "rows") rows = w;
                });
      if (!columns) r.Fail(v, where + " needs columns: [x, y, z]");
      p.columns = ColumnsOf(r, columns, where + ".columns", 3, "[x, y, z]");
      p.length_to_m = Required(r, v, unit, where, "length");
      if (rows) {
        if (!map.long_form) r.Fail(rows, "rows: is for layout: long");
        p.rows = r.String(rows, "rows");
      } else if (map.long_form) {
        r.Fail(v, where + ": with layout: long give rows: (the source name of its rows)");
      }
      map.points.push_back(std::move(p));
    });
  }
  if (!map.long_form && map.segments.empty() && map.channels.empty() && map.points.empty())
    r.Fail(root, "the mapping file maps nothing: give segments:, channels: or points:");
  return map;
}

// ---------------------------------------------------------------------------------------------
// The CSV.

// The header's names and where each mapped column is.
class Columns {
 public:
  Columns(const CsvMap& map, const std::string& csv) : map_(map), csv_(csv) {}

  void SetHeader(std::vector<std::string> names, int line) {
    names_ = std::move(names);
    header_line_ = line;
  }
  bool HasHeader() const { return header_line_ > 0; }
  std::size_t HeaderSize() const { return names_.size(); }

  // The field index of a mapped column; the map's line in errors.
  std::size_t Resolve(const Column& c) {
    std::size_t index = 0;
    if (c.name.empty()) {
      index = static_cast<std::size_t>(c.index);
      if (HasHeader() && index >= names_.size())
        throw Error(map_.file, c.line,
                    "column " + std::to_string(c.index + 1) + " is past the last of the " +
                        std::to_string(names_.size()) + " columns of " + csv_ + " (header line " +
                        std::to_string(header_line_) + ")");
    } else {
      if (!HasHeader())
        throw Error(map_.file, c.line,
                    "column '" + c.name + "' is named, but csv.header is none: give its number");
      std::vector<std::size_t> found;
      for (std::size_t i = 0; i < names_.size(); ++i)
        if (names_[i] == c.name) found.push_back(i);
      if (found.empty()) {
        std::string message = "column '" + c.name + "' is not in the header of " + csv_ +
                              " (line " + std::to_string(header_line_) + ")";
        if (const auto near = Nearest(c.name)) message += " (did you mean '" + *near + "'?)";
        throw Error(map_.file, c.line, message);
      }
      if (found.size() > 1)
        throw Error(map_.file, c.line,
                    "column '" + c.name + "' is ambiguous: columns " +
                        std::to_string(found[0] + 1) + " and " + std::to_string(found[1] + 1) +
                        " of " + csv_ + "'s header have that name (give its number)");
      index = found[0];
    }
    needed_ = std::max(needed_, index + 1);
    return index;
  }
  std::vector<std::size_t> Resolve(const std::vector<Column>& columns) {
    std::vector<std::size_t> out;
    for (const Column& c : columns) out.push_back(Resolve(c));
    return out;
  }
  const std::string& NameOf(std::size_t index) const {
    static const std::string kNone;
    return index < names_.size() ? names_[index] : kNone;
  }
  // "HX" or "column 3", for messages.
  std::string Label(std::size_t index) const {
    if (index < names_.size() && !names_[index].empty()) return names_[index];
    return "column " + std::to_string(index + 1);
  }

  // A data row must reach every mapped column; with a header it has the header's fields (more
  // only when empty: a trailing delimiter).
  void CheckFields(const std::vector<std::string_view>& fields, int line) const {
    if (HasHeader()) {
      if (fields.size() < names_.size())
        throw Error(csv_, line,
                    "expected " + std::to_string(names_.size()) + " fields (as the header, line " +
                        std::to_string(header_line_) + "), found " + std::to_string(fields.size()));
      for (std::size_t i = names_.size(); i < fields.size(); ++i)
        if (!fields[i].empty())
          throw Error(csv_, line,
                      "found " + std::to_string(fields.size()) + " fields, the header (line " +
                          std::to_string(header_line_) + ") has " + std::to_string(names_.size()));
    } else if (fields.size() < needed_) {
      throw Error(csv_, line,
                  "expected at least " + std::to_string(needed_) + " fields, found " +
                      std::to_string(fields.size()));
    }
  }

 private:
  std::optional<std::string> Nearest(const std::string& name) const {
    for (const std::string& n : names_)
      if (Lower(n) == Lower(name)) return n;
    const std::vector<std::string_view> views(names_.begin(), names_.end());
    return NearestWord(name, views);
  }

  const CsvMap& map_;
  const std::string& csv_;
  std::vector<std::string> names_;
  int header_line_ = 0;
  std::size_t needed_ = 0;
};

// A mapped pose with its columns resolved.
struct PoseReader {
  const CsvMap::Pose* spec = nullptr;
  std::vector<std::size_t> position, rotation;
};

class Reader {
 public:
  Reader(const CsvMap& map, const std::string& csv) : map_(map), csv_(csv), columns_(map, csv) {}

  Run Read(std::string_view text) {
    const CsvDialect dialect{map_.delimiter, map_.comment};
    std::vector<std::vector<std::string>> header_rows;
    std::size_t next_header = 0;
    int last_header_line = 0;
    bool resolved = false;
    ForEachCsvRow(text, csv_, dialect, [&](int line, const std::vector<std::string_view>& fields) {
      // Header lines: given, or the first record.
      const bool default_header = map_.header_lines.empty() && !map_.header_none;
      if (!resolved &&
          ((default_header && header_rows.empty()) ||
           (next_header < map_.header_lines.size() && line == map_.header_lines[next_header]))) {
        header_rows.emplace_back(fields.begin(), fields.end());
        ++next_header;
        last_header_line = line;
        return;
      }
      if (!resolved && next_header < map_.header_lines.size() &&
          line > map_.header_lines[next_header])
        throw Error(csv_, map_.header_lines[next_header],
                    "header line " + std::to_string(map_.header_lines[next_header]) +
                        " of the mapping file is blank or a comment line here");
      if (!resolved && next_header < map_.header_lines.size()) return;  // before the header
      const int first_data = map_.data_line > 0 ? map_.data_line : last_header_line + 1;
      if (line < first_data) return;  // between the header and the data: units rows and such
      if (!resolved) {
        Resolve(header_rows, last_header_line);
        resolved = true;
      }
      Row(fields, line);
    });
    if (!resolved) {
      if (next_header < map_.header_lines.size())
        throw Error(
            csv_, 0,
            "the file ends before header line " + std::to_string(map_.header_lines[next_header]));
      throw Error(csv_, 0,
                  "no data rows" + std::string(last_header_line > 0
                                                   ? " after the header (line " +
                                                         std::to_string(last_header_line) + ")"
                                                   : ""));
    }
    return Finish();
  }

 private:
  struct Named {  // per source name in the long form: its rows' times
    std::vector<double> times;
    int last_line = 0;
    int first_line = 0;
    std::size_t rows = 0;
    bool used = false;
  };

  void Resolve(const std::vector<std::vector<std::string>>& rows, int line) {
    if (!map_.header_none) {
      std::size_t n = 0;
      for (const auto& r : rows) n = std::max(n, r.size());
      std::vector<std::string> names(n);
      for (const auto& r : rows)
        for (std::size_t i = 0; i < r.size(); ++i) {
          if (r[i].empty()) continue;
          names[i] += (names[i].empty() ? "" : ".") + r[i];
        }
      columns_.SetHeader(std::move(names), line);
    }
    time_ = columns_.Resolve(map_.time);
    const auto pose_of = [&](const CsvMap::Pose& p) {
      return PoseReader{&p, columns_.Resolve(p.position), columns_.Resolve(p.rotation_columns)};
    };
    if (map_.long_form) {
      segment_column_ = columns_.Resolve(map_.segment_column);
      pose_ = pose_of(map_.pose);
    } else {
      for (const auto& s : map_.segments) segments_.push_back(pose_of(s.pose));
      wide_tracks_.resize(map_.segments.size());
    }
    for (const auto& c : map_.channels) channel_columns_.push_back(columns_.Resolve(c.column));
    for (const auto& p : map_.points) point_columns_.push_back(columns_.Resolve(p.columns));
    channel_values_.resize(map_.channels.size());
    point_values_.resize(map_.points.size());
  }

  std::optional<double> Number(std::string_view field, std::size_t column, int line,
                               bool allow_nan) const {
    if (field.empty()) return std::nullopt;
    std::optional<double> v;
    if (map_.decimal == ',') {
      std::string s(field);
      std::replace(s.begin(), s.end(), ',', '.');
      v = ParseDouble(s);
    } else {
      v = ParseDouble(field);
    }
    if (!v)
      throw Error(csv_, line,
                  columns_.Label(column) + " is not a number: '" + std::string(field) + "'");
    if (std::isinf(*v) || (!allow_nan && std::isnan(*v)))
      throw Error(csv_, line,
                  columns_.Label(column) + " is not finite: '" + std::string(field) + "'");
    return v;
  }

  double Time(const std::vector<std::string_view>& fields, int line) const {
    const auto t = Number(fields[time_], time_, line, false);
    if (!t) throw Error(csv_, line, "the time (" + columns_.Label(time_) + ") is empty");
    return *t * map_.time_to_s;
  }

  // The pose of one row in crashreel's frame, or nullopt when all its fields are empty.
  std::optional<Pose> PoseOfRow(const PoseReader& reader, const std::vector<std::string_view>& f,
                                int line, const std::string& segment) const {
    const CsvMap::Pose& spec = *reader.spec;
    std::size_t empty = 0, total = reader.position.size() + reader.rotation.size();
    for (const std::size_t c : reader.position) empty += f[c].empty();
    for (const std::size_t c : reader.rotation) empty += f[c].empty();
    if (empty == total) return std::nullopt;
    if (empty > 0) {
      for (const std::size_t c : reader.position)
        if (f[c].empty()) EmptyField(c, line, segment);
      for (const std::size_t c : reader.rotation)
        if (f[c].empty()) EmptyField(c, line, segment);
    }
    const auto value = [&](std::size_t c) { return *Number(f[c], c, line, false); };
    Eigen::Vector3d p_source;
    for (int i = 0; i < 3; ++i)
      p_source[i] = value(reader.position[static_cast<std::size_t>(i)]) * spec.length_to_m;
    Eigen::Matrix3d r_source = Eigen::Matrix3d::Identity();
    const auto where = [&] { return "segment '" + segment + "': "; };
    switch (spec.rotation) {
      case CsvMap::RotationKind::kNone:
        break;
      case CsvMap::RotationKind::kEuler: {
        Eigen::Vector3d a;
        for (int i = 0; i < 3; ++i)
          a[i] = value(reader.rotation[static_cast<std::size_t>(i)]) * spec.angle_to_rad;
        r_source = EulerToMatrix(a, spec.sequence);
        break;
      }
      case CsvMap::RotationKind::kQuaternion: {
        double v[4];
        for (int i = 0; i < 4; ++i) v[i] = value(reader.rotation[static_cast<std::size_t>(i)]);
        Eigen::Quaterniond q = spec.w_first ? Eigen::Quaterniond(v[0], v[1], v[2], v[3])
                                            : Eigen::Quaterniond(v[3], v[0], v[1], v[2]);
        const double norm = q.norm();
        if (!(norm > 1e-12)) throw Error(csv_, line, where() + "a zero quaternion (no rotation)");
        if (std::abs(norm - 1) > spec.tolerance)
          throw Error(csv_, line,
                      where() + "the quaternion's norm is " + Num(norm) + ", not 1 (tolerance " +
                          Num(spec.tolerance) + ")");
        q.normalize();
        if (spec.global_to_local) q = q.conjugate();
        r_source = q.toRotationMatrix();
        break;
      }
      case CsvMap::RotationKind::kMatrix: {
        Eigen::Matrix3d m;
        for (int i = 0; i < 9; ++i) {
          const double x = value(reader.rotation[static_cast<std::size_t>(i)]);
          if (spec.row_major)
            m(i / 3, i % 3) = x;
          else
            m(i % 3, i / 3) = x;
        }
        if (spec.global_to_local) m.transposeInPlace();
        const double off = (m.transpose() * m - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
        if (off > spec.tolerance)
          throw Error(csv_, line,
                      where() + "the matrix is not a rotation: R^T R differs from the identity " +
                          "by " + Num(off) + " (largest entry; tolerance " + Num(spec.tolerance) +
                          ")");
        const double det = m.determinant();
        if (det < 0)
          throw Error(csv_, line,
                      where() + "the matrix is a reflection (determinant " + Num(det) +
                          "), not a rotation");
        // The nearest rotation (the data's rounding removed).
        Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
        r_source = svd.matrixU() * svd.matrixV().transpose();
        break;
      }
    }
    const Eigen::Matrix3d& a = map_.axes;
    const Eigen::Matrix3d r = a * r_source * a.transpose();
    Pose pose;
    pose.q = Eigen::Quaterniond(r).normalized();
    pose.p = map_.origin + a * p_source - r * (a * spec.of);
    return pose;
  }

  [[noreturn]] void EmptyField(std::size_t c, int line, const std::string& segment) const {
    throw Error(csv_, line,
                "segment '" + segment + "': " + columns_.Label(c) +
                    " is empty but other fields of its pose are not (leave them all empty for a "
                    "gap)");
  }

  Eigen::Vector3d PointOfRow(std::size_t k, const std::vector<std::string_view>& f,
                             int line) const {
    const auto& cols = point_columns_[k];
    Eigen::Vector3d p;
    int missing = 0;
    for (int i = 0; i < 3; ++i) {
      const std::size_t c = cols[static_cast<std::size_t>(i)];
      const auto v = Number(f[c], c, line, true);
      p[i] = v ? *v : std::nan("");
      missing += !v || std::isnan(*v);
    }
    if (missing == 3) return Eigen::Vector3d::Constant(std::nan(""));
    if (missing > 0)
      throw Error(
          csv_, line,
          "point '" + map_.points[k].name + "': give x, y and z, or leave all three empty (a gap)");
    return map_.origin + map_.axes * (p * map_.points[k].length_to_m);
  }

  double ChannelOfRow(std::size_t k, const std::vector<std::string_view>& f, int line) const {
    const std::size_t c = channel_columns_[k];
    const auto v = Number(f[c], c, line, true);
    return v ? *v * map_.channels[k].to_si : std::nan("");
  }

  void Row(const std::vector<std::string_view>& fields, int line) {
    columns_.CheckFields(fields, line);
    const double t = Time(fields, line);
    if (map_.long_form) {
      LongRow(fields, line, t);
      return;
    }
    if (!times_.empty() && !(t > times_.back()))
      throw Error(csv_, line,
                  "time must increase: " + columns_.Label(time_) + " " +
                      std::string(fields[time_]) + " does not follow line " +
                      std::to_string(last_line_));
    last_line_ = line;
    times_.push_back(t);
    for (std::size_t s = 0; s < segments_.size(); ++s)
      if (const auto pose = PoseOfRow(segments_[s], fields, line, map_.segments[s].name)) {
        wide_tracks_[s].times.push_back(t);
        wide_tracks_[s].poses.push_back(*pose);
      }
    for (std::size_t k = 0; k < map_.channels.size(); ++k)
      channel_values_[k].push_back(ChannelOfRow(k, fields, line));
    for (std::size_t k = 0; k < map_.points.size(); ++k)
      point_values_[k].push_back(PointOfRow(k, fields, line));
  }

  // The crashreel segment of a long-form source name, if it is one.
  std::optional<std::string> SegmentOf(const std::string& source) const {
    if (map_.names.empty()) return source;
    for (const auto& [from, to] : map_.names)
      if (from == source) return to;
    return std::nullopt;
  }

  void LongRow(const std::vector<std::string_view>& fields, int line, double t) {
    const std::string source(fields[segment_column_]);
    if (source.empty())
      throw Error(csv_, line, "the segment (" + columns_.Label(segment_column_) + ") is empty");
    auto [it, inserted] = named_.try_emplace(source);
    Named& n = it->second;
    if (inserted) {
      n.first_line = line;
      order_.push_back(source);
    }
    if (!n.times.empty() && !(t > n.times.back()))
      throw Error(csv_, line,
                  "times of '" + source + "' must increase: " + columns_.Label(time_) + " " +
                      std::string(fields[time_]) + " does not follow line " +
                      std::to_string(n.last_line));
    n.last_line = line;
    n.times.push_back(t);
    ++n.rows;
    if (const auto segment = SegmentOf(source)) {
      n.used = true;
      if (const auto pose = PoseOfRow(pose_, fields, line, *segment)) {
        auto [s, fresh] = long_tracks_.try_emplace(*segment);
        if (fresh) segment_order_.push_back(*segment);
        s->second.times.push_back(t);
        s->second.poses.push_back(*pose);
      }
    }
    for (std::size_t k = 0; k < map_.channels.size(); ++k)
      if (map_.channels[k].rows == source) {
        n.used = true;
        channel_values_[k].push_back(ChannelOfRow(k, fields, line));
      }
    for (std::size_t k = 0; k < map_.points.size(); ++k)
      if (map_.points[k].rows == source) {
        n.used = true;
        point_values_[k].push_back(PointOfRow(k, fields, line));
      }
  }

  Run Finish() {
    Run run;
    run.source = csv_;
    run.title = map_.title;
    std::vector<std::pair<std::string, SegmentTrack>> tracks;
    std::map<std::string, std::shared_ptr<const TimeBase>> bases;  // per source name (long)
    std::shared_ptr<const TimeBase> wide_base;
    if (map_.long_form) {
      for (const std::string& name : segment_order_)
        tracks.emplace_back(name, std::move(long_tracks_.at(name)));
      for (const auto& [from, to] : map_.names)
        if (!named_.count(from))
          run.warnings.push_back(csv_ + ": no rows of '" + from + "' (names: " + from + " -> " +
                                 to + " in " + map_.file + ")");
      for (const std::string& source : order_) {
        const Named& n = named_.at(source);
        if (!n.used)
          run.warnings.push_back(csv_ + ": " + std::to_string(n.rows) + " rows of '" + source +
                                 "' (from line " + std::to_string(n.first_line) +
                                 ") skipped: the mapping file's names do not list it");
        bases[source] = TimeBase::Of(n.times);
      }
      const auto base_of = [&](const std::string& rows, int map_line) {
        const auto it = bases.find(rows);
        if (it == bases.end())
          throw Error(map_.file, map_line, "no rows of '" + rows + "' in " + csv_);
        return it->second;
      };
      for (std::size_t k = 0; k < map_.channels.size(); ++k)
        channel_bases_.push_back(base_of(map_.channels[k].rows, map_.channels[k].line));
      for (std::size_t k = 0; k < map_.points.size(); ++k)
        point_bases_.push_back(base_of(map_.points[k].rows, map_.points[k].line));
    } else {
      wide_base = TimeBase::Of(times_);
      for (std::size_t s = 0; s < map_.segments.size(); ++s) {
        if (wide_tracks_[s].times.empty())
          throw Error(map_.file, map_.segments[s].pose.line,
                      "segment '" + map_.segments[s].name + "' has no samples in " + csv_ +
                          " (its fields are empty in every row)");
        tracks.emplace_back(map_.segments[s].name, std::move(wide_tracks_[s]));
      }
      channel_bases_.assign(map_.channels.size(), wide_base);
      point_bases_.assign(map_.points.size(), wide_base);
    }

    // The sled track, and the occupant in the sled frame.
    const auto sled =
        std::find_if(tracks.begin(), tracks.end(), [](const auto& t) { return t.first == "sled"; });
    if (sled != tracks.end()) {
      run.sled = std::move(sled->second);
      tracks.erase(sled);
    }
    for (auto& [name, track] : tracks) {
      if (map_.ground && run.sled)
        for (std::size_t k = 0; k < track.times.size(); ++k)
          track.poses[k] = run.sled->Sample(track.times[k]).Inverse() * track.poses[k];
      run.poses.order.push_back(name);
      run.poses.segments[name] = std::move(track);
    }
    if (map_.ground && run.sled) {
      const TimeRange range = run.sled->Range();
      for (const std::string& name : run.poses.order) {
        const TimeRange r = run.poses.segments.at(name).Range();
        if (r.start < range.start - 1e-12 || r.end > range.end + 1e-12) {
          run.warnings.push_back(csv_ + ": segment '" + name +
                                 "' has poses outside the sled's time range; the sled's first "
                                 "or last pose is held there");
          break;
        }
      }
    }
    run.point_frame = map_.ground ? PointFrame::kGround : PointFrame::kSled;

    for (std::size_t k = 0; k < map_.channels.size(); ++k) {
      const CsvMap::ChannelSpec& spec = map_.channels[k];
      Channel c;
      c.name = spec.name;
      c.code = spec.code;
      c.description = spec.description;
      c.quantity = spec.quantity;
      c.unit_of_origin = spec.unit;
      c.cfc = spec.cfc;
      c.source = csv_ + " (" + columns_.Label(channel_columns_[k]) + ")";
      c.time = channel_bases_[k];
      c.values = std::move(channel_values_[k]);
      run.channels.push_back(std::move(c));
    }
    for (std::size_t k = 0; k < map_.points.size(); ++k) {
      PointTrack p;
      p.name = map_.points[k].name;
      p.source = csv_;
      p.time = point_bases_[k];
      p.positions = std::move(point_values_[k]);
      run.points.push_back(std::move(p));
    }
    return run;
  }

  const CsvMap& map_;
  const std::string& csv_;
  Columns columns_;
  std::size_t time_ = 0, segment_column_ = 0;
  PoseReader pose_;
  std::vector<PoseReader> segments_;
  std::vector<std::size_t> channel_columns_;
  std::vector<std::vector<std::size_t>> point_columns_;
  // Wide: the rows' times and each segment's samples.
  std::vector<double> times_;
  int last_line_ = 0;
  std::vector<SegmentTrack> wide_tracks_;
  // Long: per source name.
  std::map<std::string, Named> named_;
  std::vector<std::string> order_;
  std::map<std::string, SegmentTrack> long_tracks_;
  std::vector<std::string> segment_order_;
  std::vector<std::vector<double>> channel_values_;
  std::vector<PointPositions> point_values_;
  std::vector<std::shared_ptr<const TimeBase>> channel_bases_, point_bases_;
};

}  // namespace

CsvMap ParseCsvMap(std::string_view text, const std::string& name) {
  return ParseMap(YamlReader(text, name));
}

CsvMap ReadCsvMap(const std::filesystem::path& path) { return ParseMap(YamlReader(path)); }

Run ParseMappedCsv(std::string_view csv_text, const std::string& csv_name, const CsvMap& map) {
  return Reader(map, csv_name).Read(csv_text);
}

Run ReadMappedCsv(const std::filesystem::path& csv_path, const std::filesystem::path& map_path) {
  const CsvMap map = ReadCsvMap(map_path);
  Run run = ParseMappedCsv(ReadTextFile(csv_path.string()), csv_path.string(), map);
  if (run.title.empty()) run.title = csv_path.stem().string();
  return run;
}

}  // namespace crashreel
