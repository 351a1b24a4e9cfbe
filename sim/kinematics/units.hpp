#pragma once
/// @file
/// The one place for physical constants and units. Inside crashreel everything is SI (metres,
/// seconds, radians, kilograms, newtons); files and displays use their own units, converted at
/// the edges through the table here.

#include <optional>
#include <string>
#include <string_view>

namespace crashreel {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;
inline constexpr double kInch = 0.0254;              ///< m, exact by definition (1959)
inline constexpr double kFoot = 0.3048;              ///< m, 12 in exactly
inline constexpr double kStandardGravity = 9.80665;  ///< m/s² per g (CGPM 1901)
inline constexpr double kPoundMass = 0.45359237;     ///< kg, exact by definition (1959)
inline constexpr double kPoundForce = kPoundMass * kStandardGravity;  ///< N = 4.4482216152605
inline constexpr double kSlugInch2 = kPoundForce * kInch;             ///< kg·m² per lb·s²·in

/// What a value measures; each quantity has one SI unit in memory.
enum class Quantity {
  kTime,                 ///< s
  kLength,               ///< m
  kAngle,                ///< rad
  kVelocity,             ///< m/s
  kAcceleration,         ///< m/s²
  kAngularVelocity,      ///< rad/s
  kAngularAcceleration,  ///< rad/s²
  kForce,                ///< N
  kMoment,               ///< N·m
  kMass,                 ///< kg
  kPressure,             ///< Pa
  kEnergy,               ///< J
  kDimensionless,        ///< 1
};

/// The SI unit a quantity is held in: "m/s^2", "N", "N m", "rad", ...
std::string_view SiUnit(Quantity q);
/// "acceleration", "force", ...
std::string_view QuantityName(Quantity q);

/// A unit as files write it, and its factor to SI: value_si = value * to_si.
struct Unit {
  Quantity quantity = Quantity::kDimensionless;
  double to_si = 1;
};

/// Units accepted in file headers and channel names, case-sensitive (N, not n): time s, ms;
/// length m, mm, cm, in, ft; angle deg, rad; velocity mps (m/s), kmph (km/h), ftps (ft/s), inps;
/// acceleration g, mps2 (m/s^2), ftps2, inps2; angular velocity radps (rad/s), degps (deg/s);
/// angular acceleration radps2, degps2; force N, kN, lb, lbf; moment Nm (N m, N.m), kNm, inlb,
/// ftlb; mass kg, lbm, tonne, gram; pressure Pa, kPa, MPa, psi; energy J, kJ; dimensionless 1, ""
/// none. Spellings with '/', '^' and spaces ("m/s^2", "N m", "ft-lb") are accepted too.
std::optional<Unit> ParseUnit(std::string_view name);
/// The accepted names of one quantity's units, for messages: "m, mm, cm, in, ft".
std::string UnitNames(Quantity q);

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

}  // namespace crashreel
