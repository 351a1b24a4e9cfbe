#pragma once
/// @file
/// The one validating YAML reader behind every YAML file crashreel reads (scenes, occupants,
/// camera scripts, simulation configs, mapping files, studies): a parsed document with its file
/// name, and checked accessors that throw crashreel::Error "file:line: message" naming the
/// node's line, refusing unknown keys with the nearest known one, repeated keys and non-text
/// keys. yaml-cpp stays inside io (this header is internal).

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/kinematics/error.hpp"

namespace crashreel {

/// A key that a map does not take (thrown by YamlReader::ForEach): the key, and the nearest one
/// the map takes (empty when none is near), for callers that address keys by path (studies).
class UnknownKeyError : public Error {
 public:
  UnknownKeyError(const std::string& file, int line, const std::string& message, std::string key,
                  std::string nearest)
      : Error(file, line, message), key_(std::move(key)), nearest_(std::move(nearest)) {}
  const std::string& key() const { return key_; }
  const std::string& nearest() const { return nearest_; }

 private:
  std::string key_, nearest_;
};

class YamlReader {
 public:
  /// Reads and parses a file whose top level must be a map.
  explicit YamlReader(const std::filesystem::path& path);
  /// Parses `text`; `name` is the file it came from, for messages.
  YamlReader(std::string_view text, const std::string& name);

  const YAML::Node& root() const { return root_; }
  const std::string& name() const { return name_; }
  /// The folder relative paths in the file are relative to.
  std::filesystem::path Dir() const { return path_.parent_path(); }

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& message) const;
  /// 1-based line of a node.
  static int Line(const YAML::Node& node) { return node.Mark().line + 1; }

  /// A map key as text; YAML also allows lists, maps and null as keys, which no key here is.
  std::string Key(const YAML::Node& key) const;
  /// Calls `handle(key, value)` for every entry of a map in file order, refusing repeated keys
  /// and keys not in `allowed` (suggesting the nearest, else listing them); `where` names the
  /// map in messages ("camera", "the simulation config").
  void ForEach(const YAML::Node& map, std::string_view where,
               const std::vector<std::string_view>& allowed,
               const std::function<void(const std::string&, const YAML::Node&)>& handle) const;

  std::string String(const YAML::Node& node, const std::string& key) const;
  /// A finite number.
  double Number(const YAML::Node& node, const std::string& key) const;
  double Positive(const YAML::Node& node, const std::string& key) const;
  double NonNegative(const YAML::Node& node, const std::string& key) const;
  double Within(const YAML::Node& node, const std::string& key, double lo, double hi) const;
  int Integer(const YAML::Node& node, const std::string& key, int lo, int hi) const;
  bool Bool(const YAML::Node& node, const std::string& key) const;
  /// A list of N numbers; `form` shows the expected shape in messages ("[x, z]").
  template <int N>
  Eigen::Matrix<double, N, 1> Vector(const YAML::Node& node, const std::string& key,
                                     const std::string& form = "") const {
    if (!node.IsSequence() || node.size() != N) FailVector(node, key, N, form);
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = Number(node[i], key);
    return v;
  }
  /// "#rrggbb".
  Eigen::Vector3f Color(const YAML::Node& node, const std::string& key) const;
  /// A length unit name, as metres per unit.
  double LengthUnit(const YAML::Node& node, const std::string& key) const;
  /// A path relative to this file's folder (absolute paths as they are); it must exist.
  std::filesystem::path File(const YAML::Node& node, const std::string& key) const;
  /// One of `choices` as text.
  std::string OneOf(const YAML::Node& node, const std::string& key,
                    const std::vector<std::string_view>& choices) const;
  /// One of `choices`, mapped to its value.
  template <typename E>
  E Choice(const YAML::Node& node, const std::string& key,
           std::initializer_list<std::pair<std::string_view, E>> choices) const {
    std::vector<std::string_view> names;
    for (const auto& choice : choices) names.push_back(choice.first);
    const std::string s = OneOf(node, key, names);
    for (const auto& [name, value] : choices)
      if (s == name) return value;
    Fail(node, key);  // not reached: OneOf refused it
  }

  static std::string Join(const std::vector<std::string_view>& words);

 private:
  void Parse(std::string_view text);
  [[noreturn]] void FailVector(const YAML::Node& node, const std::string& key, int n,
                               const std::string& form) const;

  std::filesystem::path path_;
  std::string name_;
  YAML::Node root_;
};

}  // namespace crashreel
