#pragma once
/// @file
/// Command-line arguments of crashreel's subcommands: flags with and without values,
/// positional arguments, and strict number parsing with messages that name the flag.

#include <initializer_list>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/text.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel::cli {

struct Flag {
  std::string_view name;
  bool takes_value;
  bool repeats = false;  ///< may be given several times (--time 0.05 --time 0.1)
};

/// Parsed arguments; `-o` is an alias of `--output`.
struct Arguments {
  std::vector<std::string> positional;
  std::map<std::string, std::string> values;
  std::map<std::string, std::vector<std::string>> repeated;
  std::set<std::string> switches;

  const std::string* Value(const std::string& name) const {
    const auto it = values.find(name);
    return it == values.end() ? nullptr : &it->second;
  }
  bool Has(const std::string& name) const { return switches.count(name) || values.count(name); }
};

/// Parses args[1..] (args[0] is the command) against the flags `command` accepts. Throws
/// UsageError for unknown flags (suggesting the nearest), missing values and repeats.
Arguments Parse(const std::string& command, const std::vector<std::string>& args,
                std::vector<Flag> flags);

/// "0.085", "85ms" or "0.085s" in seconds.
double ParseSeconds(const std::string& flag, const std::string& text);
double ParsePositive(const std::string& flag, const std::string& text);
int ParseInt(const std::string& flag, const std::string& text, int lo, int hi);

template <typename E>
E ParseChoice(const std::string& flag, const std::string& text,
              std::initializer_list<std::pair<std::string_view, E>> choices) {
  std::vector<std::string_view> names;
  for (const auto& [name, value] : choices) {
    if (text == name) return value;
    names.push_back(name);
  }
  throw UsageError(OneOfMessage(flag, text, names));
}

}  // namespace crashreel::cli
