#include "io/study.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "io/internal/yaml_reader.hpp"
#include "io/sim_config.hpp"
#include "io/text.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxVariants = 1000000;
constexpr std::size_t kMaxValues = 100000;

// An error's message without its "file:line: " (the study names its own place).
std::string Bare(const Error& e) {
  const std::string what = e.what();
  if (e.file().empty()) return what;
  const std::string prefix =
      e.line() > 0 ? e.file() + ":" + std::to_string(e.line()) + ": " : e.file() + ": ";
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

std::vector<std::string> Split(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

std::string Join(const std::vector<std::string>& parts) {
  std::string s;
  for (const std::string& p : parts) s += (s.empty() ? "" : ".") + p;
  return s;
}

// A node as YAML text: a scalar's own text, lists and maps in flow style on one line.
std::string NodeText(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

// The short forms the config reader takes for a map: `restraint: lap` is
// `restraint: { type: lap }` and so on.
const char* ShortFormKey(const std::string& key) {
  if (key == "restraint") return "type";
  if (key == "occupant") return "model";
  if (key == "posture") return "file";
  return nullptr;
}

// A relative file name in the config, made absolute against the base's folder.
void Absolute(YAML::Node node, const fs::path& dir) {
  if (!node.IsScalar() || node.Scalar().empty()) return;
  const fs::path p = node.Scalar();
  if (p.is_relative()) node = (dir / p).lexically_normal().string();
}

std::string FormatNumber(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

}  // namespace

std::string ApplyKeyPaths(const std::string& base_text, const fs::path& base,
                          const std::vector<std::pair<std::string, std::string>>& values) {
  const YamlReader reader(base_text, base.string());
  YAML::Node root = YAML::Clone(reader.root());
  for (const auto& [path, value] : values) {
    const std::vector<std::string> parts = Split(path);
    YAML::Node node = root;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      YAML::Node next = node[parts[i]];
      if (!next.IsDefined() || next.IsNull()) {
        node[parts[i]] = YAML::Node(YAML::NodeType::Map);
      } else if (!next.IsMap()) {
        YAML::Node map(YAML::NodeType::Map);
        if (const char* key = ShortFormKey(parts[i]); key && next.IsScalar() && i == 0)
          map[key] = next.Scalar();
        node[parts[i]] = map;
      }
      YAML::Node child = node[parts[i]];
      node.reset(child);
    }
    const bool structured = !value.empty() && (value.front() == '{' || value.front() == '[');
    if (structured) {
      try {
        node[parts.back()] = YAML::Load(value);
      } catch (const YAML::Exception& e) {
        throw Error(path + ": the value '" + value + "' is not YAML: " + e.msg);
      }
    } else {
      node[parts.back()] = value;
    }
  }
  // File names relative to the base's folder, so the text reads the same from anywhere.
  const fs::path dir = fs::absolute(base).parent_path();
  if (root["pulse"].IsMap() && root["pulse"]["table"]) Absolute(root["pulse"]["table"], dir);
  if (root["posture"].IsScalar()) Absolute(root["posture"], dir);
  if (root["posture"].IsMap() && root["posture"]["file"]) Absolute(root["posture"]["file"], dir);
  YAML::Emitter e;
  e << root;
  return std::string(e.c_str()) + "\n";
}

std::string ApplyKeyPaths(const fs::path& base,
                          const std::vector<std::pair<std::string, std::string>>& values) {
  return ApplyKeyPaths(ReadTextFile(base.string()), base, values);
}

std::string VariantConfig(const StudySpec& spec, const StudyVariant& variant) {
  std::vector<std::pair<std::string, std::string>> values;
  for (std::size_t k = 0; k < spec.parameters.size(); ++k)
    values.emplace_back(spec.parameters[k].path, variant.values[k]);
  return ApplyKeyPaths(spec.base, values);
}

std::vector<std::pair<std::string, std::string>> ConfigKeyPaths(const std::string& config_text,
                                                                const std::string& name) {
  const YamlReader reader(config_text, name);
  std::vector<std::pair<std::string, std::string>> out;
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& node,
                                                                        const std::string& at) {
    if (!node.IsMap()) {
      out.emplace_back(at, NodeText(node));
      return;
    }
    for (const auto& entry : node)
      walk(entry.second, (at.empty() ? "" : at + ".") + reader.Key(entry.first));
  };
  walk(reader.root(), "");
  return out;
}

std::vector<StudyVariant> ExpandStudy(const StudySpec& spec) {
  std::vector<StudyVariant> variants;
  const std::size_t n = spec.parameters.size();
  if (n == 0) return {StudyVariant{}};
  if (spec.zip) {
    for (std::size_t i = 0; i < spec.parameters[0].values.size(); ++i) {
      StudyVariant v;
      v.index = static_cast<int>(i);
      for (const StudyParameter& p : spec.parameters) v.values.push_back(p.values[i]);
      variants.push_back(std::move(v));
    }
    return variants;
  }
  std::vector<std::size_t> at(n, 0);
  while (true) {
    StudyVariant v;
    v.index = static_cast<int>(variants.size());
    for (std::size_t k = 0; k < n; ++k) v.values.push_back(spec.parameters[k].values[at[k]]);
    variants.push_back(std::move(v));
    // The last parameter fastest, as nested loops in the order written.
    std::size_t k = n;
    while (k > 0) {
      --k;
      if (++at[k] < spec.parameters[k].values.size()) break;
      at[k] = 0;
      if (k == 0) return variants;
    }
  }
}

StudySpec ParseStudy(const std::string& text, const fs::path& file,
                     const std::vector<std::string>& figures, bool check_values) {
  const YamlReader r(text, file.string());
  StudySpec s;
  s.file = file;
  std::vector<std::string_view> figure_names(figures.begin(), figures.end());
  auto figure = [&](const YAML::Node& node, const std::string& what) {
    const std::string name = r.String(node, what);
    if (!IsOneOf(name, figure_names)) {
      std::string message = what + " '" + name + "' is not a figure of a run's summary";
      if (const auto near = NearestWord(name, figure_names))
        message += " (did you mean '" + *near + "'?)";
      else
        message += " (figures: " + YamlReader::Join(figure_names) + ")";
      r.Fail(node, message);
    }
    return name;
  };
  std::optional<YAML::Node> vary, plots, sheet, base_node;
  r.ForEach(
      r.root(), "the study",
      {"base", "title", "vary", "combine", "results", "plots", "stills", "contact_sheet", "movies"},
      [&](const std::string& key, const YAML::Node& v) {
        if (key == "base") {
          s.base = r.File(v, "base");
          base_node.emplace(v);
        }
        if (key == "title") s.title = r.String(v, "title");
        if (key == "vary") vary.emplace(v);
        if (key == "combine") s.zip = r.OneOf(v, "combine", {"grid", "zip"}) == "zip";
        if (key == "results") {
          if (!v.IsSequence()) r.Fail(v, "results must be a list of summary figures");
          for (const auto& item : v) {
            const std::string name = figure(item, "result");
            if (IsOneOf(name, std::vector<std::string_view>(s.results.begin(), s.results.end())))
              r.Fail(item, "result '" + name + "' is listed twice");
            s.results.push_back(name);
          }
        }
        if (key == "plots") plots.emplace(v);
        if (key == "stills") {
          r.ForEach(v, "stills", {"at", "size"}, [&](const std::string& k, const YAML::Node& n) {
            if (k == "size") {
              r.Vector<2>(n, "stills size", "[width, height] (pixels)");
              s.still_width = r.Integer(n[0], "stills width", 16, 4096);
              s.still_height = r.Integer(n[1], "stills height", 16, 4096);
            }
            if (k != "at") return;
            if (!n.IsSequence() || n.size() == 0)
              r.Fail(n,
                     "stills at must be a list of instants (head-strike, "
                     "max-excursion or a time in s)");
            for (const auto& item : n) {
              StudyStill still;
              const std::string t = r.String(item, "stills at");
              if (t == "head-strike") {
                still.kind = StudyStill::Kind::kHeadStrike;
                still.name = t;
              } else if (t == "max-excursion") {
                still.kind = StudyStill::Kind::kMaxExcursion;
                still.name = t;
              } else {
                const auto seconds = ParseDouble(t);
                if (!seconds || !std::isfinite(*seconds) || *seconds < 0)
                  r.Fail(item,
                         "stills at '" + t + "' is not head-strike, max-excursion or a time in s");
                still.time = *seconds;
                still.name = "t" + FormatNumber(*seconds) + "s";
              }
              for (const StudyStill& other : s.stills)
                if (other.name == still.name) r.Fail(item, "stills at '" + t + "' is listed twice");
              s.stills.push_back(still);
            }
          });
          if (s.stills.empty()) r.Fail(v, "stills needs at: a list of instants");
        }
        if (key == "contact_sheet") sheet.emplace(v);
        if (key == "movies") s.movies = r.Bool(v, "movies");
      });
  if (!base_node) r.Fail(r.root(), "the study needs a base: the simulation config it varies");
  // The base on its own: its own errors name its own file.
  const std::string base_text = ReadTextFile(s.base.string());
  if (check_values) (void)ParseSimConfig(base_text, s.base.string());

  if (!vary) r.Fail(r.root(), "the study needs vary: the key paths and their values");
  if (!vary->IsMap() || vary->size() == 0)
    r.Fail(*vary, "vary must be a map of key paths to values (a list, or a range)");
  std::map<std::string, int> seen;
  for (const auto& entry : *vary) {
    StudyParameter p;
    p.path = r.Key(entry.first);
    p.line = YamlReader::Line(entry.first);
    if (const auto [it, inserted] = seen.try_emplace(p.path, p.line); !inserted)
      r.Fail(entry.first, "key path '" + p.path + "' repeats line " + std::to_string(it->second));
    for (const std::string& part : Split(p.path))
      if (part.empty()) r.Fail(entry.first, "key path '" + p.path + "' has an empty key");
    const YAML::Node& v = entry.second;
    std::vector<YAML::Node> value_nodes;  // for the line of each value's message
    if (v.IsSequence()) {
      if (v.size() == 0) r.Fail(v, "vary " + p.path + " has no values");
      if (v.size() > kMaxValues) r.Fail(v, "vary " + p.path + " has too many values");
      for (const auto& item : v) {
        if (item.IsNull()) r.Fail(item, "vary " + p.path + " has an empty value");
        p.values.push_back(NodeText(item));
        value_nodes.push_back(item);
      }
    } else if (v.IsMap()) {
      std::optional<double> from, to, step;
      std::optional<int> count;
      r.ForEach(v, "vary " + p.path + " range", {"from", "to", "step", "count"},
                [&](const std::string& k, const YAML::Node& n) {
                  if (k == "from") from = r.Number(n, "from");
                  if (k == "to") to = r.Number(n, "to");
                  if (k == "step") step = r.Positive(n, "step");
                  if (k == "count") count = r.Integer(n, "count", 1, static_cast<int>(kMaxValues));
                });
      if (!from || !to) r.Fail(v, "vary " + p.path + " range needs from and to");
      if (step.has_value() == count.has_value())
        r.Fail(v, "vary " + p.path + " range needs step or count (one of them)");
      if (step) {
        if (*to < *from)
          r.Fail(v, "vary " + p.path + " range is empty: from " + FormatNumber(*from) + " to " +
                        FormatNumber(*to) + " by step " + FormatNumber(*step) +
                        " has no value (to must not be below from)");
        const double n = std::floor((*to - *from) / *step * (1 + 1e-12) + 1e-9);
        if (n + 1 > static_cast<double>(kMaxValues))
          r.Fail(v, "vary " + p.path + " range has too many values");
        for (int i = 0; i <= static_cast<int>(n); ++i)
          p.values.push_back(FormatNumber(*from + i * *step));
      } else {
        for (int i = 0; i < *count; ++i)
          p.values.push_back(
              FormatNumber(*count == 1 ? *from : *from + (*to - *from) * i / (*count - 1)));
      }
      value_nodes.assign(p.values.size(), v);
    } else {
      r.Fail(v,
             "vary " + p.path + " must be a list of values or a range { from, to, step | count }");
    }
    // Each value alone on the base, through the config reader.
    const std::vector<std::string> parts = Split(p.path);
    for (std::size_t i = 0; check_values && i < p.values.size(); ++i) {
      try {
        (void)ParseSimConfig(ApplyKeyPaths(base_text, s.base, {{p.path, p.values[i]}}),
                             s.base.string());
      } catch (const UnknownKeyError& e) {
        std::vector<std::string> near = parts;
        bool found = false;
        for (std::string& part : near)
          if (part == e.key() && !e.nearest().empty()) {
            part = e.nearest();
            found = true;
            break;
          }
        if (found)
          r.Fail(entry.first,
                 "unknown key path '" + p.path + "' (did you mean '" + Join(near) + "'?)");
        r.Fail(IsOneOf(e.key(), std::vector<std::string_view>(parts.begin(), parts.end()))
                   ? entry.first
                   : value_nodes[i],
               "key path '" + p.path + "' = " + p.values[i] + ": " + Bare(e));
      } catch (const Error& e) {
        r.Fail(value_nodes[i], "vary " + p.path + " = " + p.values[i] + ": " + Bare(e) + " (in " +
                                   s.base.string() + " with this value)");
      }
    }
    s.parameters.push_back(std::move(p));
  }
  std::size_t variants = 1;
  for (const StudyParameter& p : s.parameters) {
    if (s.zip && p.values.size() != s.parameters[0].values.size())
      r.Fail(*vary,
             "combine zip needs every key path to have as many values: " + s.parameters[0].path +
                 " has " + std::to_string(s.parameters[0].values.size()) + ", " + p.path + " has " +
                 std::to_string(p.values.size()));
    variants = s.zip ? p.values.size() : variants * p.values.size();
    if (variants > kMaxVariants)
      r.Fail(*vary, "the study has more than " + std::to_string(kMaxVariants) + " variants");
  }

  if (plots) {
    if (!plots->IsSequence()) r.Fail(*plots, "plots must be a list of { x, y } maps");
    std::vector<std::string_view> paths;
    for (const StudyParameter& p : s.parameters) paths.push_back(p.path);
    for (const auto& item : *plots) {
      StudyPlot plot;
      plot.line = YamlReader::Line(item);
      r.ForEach(item, "a plot", {"x", "y", "right", "title"},
                [&](const std::string& k, const YAML::Node& n) {
                  if (k == "title") plot.title = r.String(n, "plot title");
                  if (k == "right") plot.right = figure(n, "plot right");
                  if (k == "x") {
                    plot.x = r.String(n, "plot x");
                    if (!IsOneOf(plot.x, paths)) {
                      std::string message =
                          "plot x '" + plot.x + "' is not a key path the study varies";
                      if (const auto near = NearestWord(plot.x, paths))
                        message += " (did you mean '" + *near + "'?)";
                      r.Fail(n, message + " (it varies " + YamlReader::Join(paths) + ")");
                    }
                  }
                  if (k == "y") {
                    if (n.IsScalar()) {
                      plot.y.push_back(figure(n, "plot y"));
                    } else {
                      if (!n.IsSequence() || n.size() < 1 || n.size() > 4)
                        r.Fail(n,
                               "plot y must be a figure or a list of up to four (panels on "
                               "one x axis)");
                      for (const auto& f : n) plot.y.push_back(figure(f, "plot y"));
                    }
                  }
                });
      if (plot.x.empty() || plot.y.empty()) r.Fail(item, "a plot needs x (a key path) and y");
      if (!plot.right.empty() && plot.y.size() != 1)
        r.Fail(item["right"],
               "plot right (a figure on a right y axis) needs a single y figure, not " +
                   std::to_string(plot.y.size()) + " panels");
      for (const StudyParameter& p : s.parameters)
        if (p.path == plot.x)
          for (const std::string& value : p.values)
            if (!ParseDouble(value))
              r.Fail(item["x"], "plot x '" + plot.x + "' takes the value '" + value +
                                    "', not a number: a plot needs numbers on its x axis");
      std::vector<std::string> plotted = plot.y;
      if (!plot.right.empty()) plotted.push_back(plot.right);
      for (const std::string& y : plotted)
        if (!IsOneOf(y, std::vector<std::string_view>(s.results.begin(), s.results.end())))
          s.results.push_back(y);
      s.plots.push_back(std::move(plot));
    }
  }
  if (sheet) {
    const std::string name = r.String(*sheet, "contact_sheet");
    std::vector<std::string_view> names;
    for (const StudyStill& still : s.stills) names.push_back(still.name);
    if (names.empty()) r.Fail(*sheet, "contact_sheet needs stills (stills: { at: [...] })");
    if (!IsOneOf(name, names)) r.Fail(*sheet, OneOfMessage("contact_sheet", name, names));
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == name) s.contact_sheet = static_cast<int>(k);
  }
  return s;
}

StudySpec ReadStudy(const fs::path& file, const std::vector<std::string>& figures,
                    bool check_values) {
  return ParseStudy(ReadTextFile(file.string()), file, figures, check_values);
}

}  // namespace crashreel
