#include "io/internal/yaml_reader.hpp"

#include <cmath>
#include <cstdio>
#include <map>

#include "io/text.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel {

YamlReader::YamlReader(const std::filesystem::path& path) : path_(path), name_(path.string()) {
  Parse(ReadTextFile(name_));
}

YamlReader::YamlReader(std::string_view text, const std::string& name) : path_(name), name_(name) {
  Parse(text);
}

void YamlReader::Parse(std::string_view text) {
  try {
    root_ = YAML::Load(std::string(text));
  } catch (const YAML::ParserException& e) {
    throw Error(name_, e.mark.line + 1, "YAML syntax error: " + e.msg);
  }
  if (!root_.IsDefined() || root_.IsNull()) throw Error(name_, 0, "empty file");
  if (!root_.IsMap()) Fail(root_, "expected a map of keys at the top level");
}

void YamlReader::Fail(const YAML::Node& node, const std::string& message) const {
  throw Error(name_, Line(node), message);
}

std::string YamlReader::Key(const YAML::Node& key) const {
  if (!key.IsScalar()) Fail(key, "a key must be text, not a list, a map or nothing");
  return key.Scalar();
}

void YamlReader::ForEach(
    const YAML::Node& map, std::string_view where, const std::vector<std::string_view>& allowed,
    const std::function<void(const std::string&, const YAML::Node&)>& handle) const {
  if (!map.IsMap()) Fail(map, std::string(where) + " must be a map of keys");
  std::map<std::string, int> seen;  // YAML forbids repeated keys; yaml-cpp keeps both
  for (const auto& entry : map) {
    const std::string key = Key(entry.first);
    if (const auto [it, inserted] = seen.try_emplace(key, Line(entry.first)); !inserted)
      Fail(entry.first, "key '" + key + "' repeats line " + std::to_string(it->second));
    if (!IsOneOf(key, allowed)) {
      std::string message = "unknown key '" + key + "' in " + std::string(where);
      const auto near = NearestWord(key, allowed);
      if (near)
        message += " (did you mean '" + *near + "'?)";
      else
        message += " (known keys: " + Join(allowed) + ")";
      throw UnknownKeyError(name_, Line(entry.first), message, key, near.value_or(""));
    }
    handle(key, entry.second);
  }
}

std::string YamlReader::String(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) Fail(node, key + " must be a text value");
  return node.Scalar();
}

double YamlReader::Number(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) Fail(node, key + " must be a number");
  const auto value = ParseDouble(node.Scalar());
  if (!value) Fail(node, key + " is not a number: '" + node.Scalar() + "'");
  if (!std::isfinite(*value)) Fail(node, key + " is not finite: '" + node.Scalar() + "'");
  return *value;
}

double YamlReader::Positive(const YAML::Node& node, const std::string& key) const {
  const double v = Number(node, key);
  if (!(v > 0)) Fail(node, key + " must be greater than 0, got " + node.Scalar());
  return v;
}

double YamlReader::NonNegative(const YAML::Node& node, const std::string& key) const {
  const double v = Number(node, key);
  if (v < 0) Fail(node, key + " must not be negative, got " + node.Scalar());
  return v;
}

double YamlReader::Within(const YAML::Node& node, const std::string& key, double lo,
                          double hi) const {
  const double v = Number(node, key);
  if (v < lo || v > hi) {
    char range[96];
    std::snprintf(range, sizeof range, " must be from %g to %g, got ", lo, hi);
    Fail(node, key + range + node.Scalar());
  }
  return v;
}

int YamlReader::Integer(const YAML::Node& node, const std::string& key, int lo, int hi) const {
  const double v = Number(node, key);
  if (v != std::floor(v) || v < lo || v > hi)
    Fail(node, key + " must be a whole number from " + std::to_string(lo) + " to " +
                   std::to_string(hi) + ", got " + node.Scalar());
  return static_cast<int>(v);
}

bool YamlReader::Bool(const YAML::Node& node, const std::string& key) const {
  if (node.IsScalar()) {
    const std::string& s = node.Scalar();
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
  }
  Fail(node, key + " must be true or false");
}

void YamlReader::FailVector(const YAML::Node& node, const std::string& key, int n,
                            const std::string& form) const {
  std::string example = form;
  if (example.empty()) {
    example = "e.g. [0";
    for (int i = 1; i < n; ++i) example += ", 0";
    example += "]";
  }
  static const char* const kWords[] = {"zero", "one", "two",   "three", "four",
                                       "five", "six", "seven", "eight", "nine"};
  const std::string count = n < 10 ? kWords[n] : std::to_string(n);
  Fail(node,
       key + " must be a list of " + count + " numbers" + (form.empty() ? ", " : " ") + example);
}

Eigen::Vector3f YamlReader::Color(const YAML::Node& node, const std::string& key) const {
  const std::string s = node.IsScalar() ? node.Scalar() : "";
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  bool ok = s.size() == 7 && s[0] == '#';
  Eigen::Vector3f color;
  for (int i = 0; ok && i < 3; ++i) {
    const int hi = hex(s[1 + 2 * i]), lo = hex(s[2 + 2 * i]);
    ok = hi >= 0 && lo >= 0;
    color[i] = static_cast<float>(hi * 16 + lo) / 255.0f;
  }
  if (!ok) Fail(node, key + " must be a colour \"#rrggbb\" (quoted in YAML), got '" + s + "'");
  return color;
}

double YamlReader::LengthUnit(const YAML::Node& node, const std::string& key) const {
  const std::string unit = String(node, key);
  const auto scale = LengthToMetres(unit);
  if (!scale)
    Fail(node,
         key + ": unknown length unit '" + unit + "' (use " + std::string(LengthUnitNames()) + ")");
  return *scale;
}

std::filesystem::path YamlReader::File(const YAML::Node& node, const std::string& key) const {
  const std::string relative = String(node, key);
  if (relative.empty()) Fail(node, key + " is empty");
  std::filesystem::path p = relative;
  if (p.is_relative()) p = (Dir() / p).lexically_normal();
  std::error_code ec;
  if (!std::filesystem::exists(p, ec))
    Fail(node, key + ": file '" + p.string() + "' does not exist");
  return p;
}

std::string YamlReader::OneOf(const YAML::Node& node, const std::string& key,
                              const std::vector<std::string_view>& choices) const {
  const std::string s = String(node, key);
  if (!IsOneOf(s, choices)) Fail(node, OneOfMessage(key, s, choices));
  return s;
}

std::string YamlReader::Join(const std::vector<std::string_view>& words) {
  std::string out;
  for (const auto w : words) out += (out.empty() ? "" : ", ") + std::string(w);
  return out;
}

}  // namespace crashreel
