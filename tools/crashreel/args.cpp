#include "tools/crashreel/args.hpp"

#include <algorithm>
#include <cmath>

namespace crashreel::cli {

Arguments Parse(const std::string& command, const std::vector<std::string>& args,
                std::vector<Flag> flags) {
  Arguments out;
  std::vector<std::string_view> names;
  for (const Flag& f : flags) names.push_back(f.name);
  for (std::size_t i = 1; i < args.size(); ++i) {
    std::string arg = args[i];
    if (arg == "-o") arg = "--output";
    if (arg.size() < 2 || arg[0] != '-') {
      out.positional.push_back(arg);
      continue;
    }
    std::string value;
    bool inline_value = false;
    if (const auto eq = arg.find('='); eq != std::string::npos && arg.starts_with("--")) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
      inline_value = true;
    }
    const auto flag =
        std::find_if(flags.begin(), flags.end(), [&](const Flag& f) { return f.name == arg; });
    if (flag == flags.end()) {
      std::string message = "unknown option '" + arg + "' for '" + command + "'";
      if (const auto near = NearestWord(arg, names)) message += " (did you mean '" + *near + "'?)";
      throw UsageError(message + "; see crashreel --help");
    }
    if (!flag->takes_value) {
      if (inline_value) throw UsageError("option " + arg + " takes no value");
      out.switches.insert(arg);
      continue;
    }
    if (!inline_value) {
      if (i + 1 >= args.size()) throw UsageError("option " + arg + " needs a value");
      value = args[++i];
    }
    if (out.values.count(arg) && !flag->repeats)
      throw UsageError("option " + arg + " is given twice");
    out.values[arg] = value;
    out.repeated[arg].push_back(value);
  }
  return out;
}

double ParseSeconds(const std::string& flag, const std::string& text) {
  std::string_view s = text;
  double scale = 1;
  if (s.ends_with("ms")) {
    s.remove_suffix(2);
    scale = 1e-3;
  } else if (s.ends_with("s")) {
    s.remove_suffix(1);
  }
  const auto v = ParseDouble(s);
  if (!v || !std::isfinite(*v))
    throw UsageError(flag + " needs a time in seconds (e.g. 0.085 or 85ms), got '" + text + "'");
  return *v * scale;
}

double ParsePositive(const std::string& flag, const std::string& text) {
  const auto v = ParseDouble(text);
  if (!v || !std::isfinite(*v) || *v <= 0)
    throw UsageError(flag + " needs a number greater than 0, got '" + text + "'");
  return *v;
}

int ParseInt(const std::string& flag, const std::string& text, int lo, int hi) {
  const auto v = ParseDouble(text);
  if (!v || *v != std::floor(*v) || *v < lo || *v > hi)
    throw UsageError(flag + " needs a whole number from " + std::to_string(lo) + " to " +
                     std::to_string(hi) + ", got '" + text + "'");
  return static_cast<int>(*v);
}

}  // namespace crashreel::cli
