#pragma once
/// @file
/// Channel files: test or simulation data in wide CSV with units in the column names,
///   time_s,head_ax_g,head_ay_g,head_az_g,lumbar_fz_lb
/// One time column (time_s or time_ms, anywhere), then any number of channels named
/// `<name>_<unit>`. Units are converted on reading, so each kind has one unit in memory:
///   acceleration  g, mps2, ftps2        -> g (standard gravity 9.80665 m/s^2)
///   force         N, kN, lb, lbf        -> N (1 lbf = 4.4482216152605 N)
///   moment        Nm, inlb, ftlb        -> N m
///   length        m, mm, cm, in, ft     -> m
/// Units are case-sensitive (N, not n); any other unit is refused. Blank lines and lines
/// starting with '#' are skipped. Same error contract as the pose reader: "file:line: message".

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace crashreel {

enum class ChannelKind { kAcceleration, kForce, kMoment, kLength };

struct Channel {
  std::string name;    ///< without the unit: "head_ax"
  std::string column;  ///< as in the header: "head_ax_mps2"
  ChannelKind kind = ChannelKind::kAcceleration;
  std::vector<double> values;  ///< in g, N, N m or m
};

struct ChannelTable {
  std::string file;
  std::string time_column;    ///< "time_s" or "time_ms", for messages
  std::vector<double> times;  ///< s, strictly increasing, at least two
  std::vector<Channel> channels;

  /// By name ("head_ax") or by column ("head_ax_g"); nullptr when absent.
  const Channel* Find(std::string_view name_or_column) const;
};

/// The unit in memory of a kind: "g", "N", "N m", "m".
std::string_view UnitOf(ChannelKind kind);

/// Parses CSV text; `file` names it in messages. Throws crashreel::Error "file:line: message".
ChannelTable ParseChannelsCsv(std::string_view text, const std::string& file);
ChannelTable ReadChannelsCsv(const std::filesystem::path& path);

}  // namespace crashreel
