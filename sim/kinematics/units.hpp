#pragma once
/// @file
/// Unit names accepted in file headers and scene keys, and their factors to SI.
/// Internally crashreel works in metres, seconds and radians.

#include <optional>
#include <string_view>

namespace crashreel {

/// Metres per unit for "m", "mm", "cm", "in", "ft"; nullopt for anything else.
std::optional<double> LengthToMetres(std::string_view unit);
/// Seconds per unit for "s", "ms"; nullopt for anything else.
std::optional<double> TimeToSeconds(std::string_view unit);
/// Radians per unit for "deg", "rad"; nullopt for anything else.
std::optional<double> AngleToRadians(std::string_view unit);

/// The accepted names, for messages: "m, mm, cm, in, ft".
std::string_view LengthUnitNames();
std::string_view TimeUnitNames();
std::string_view AngleUnitNames();

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;

}  // namespace crashreel
