#include "sim/kinematics/units.hpp"

#include <array>

namespace crashreel {
namespace {

struct Entry {
  std::string_view name;
  Quantity quantity;
  double to_si;
  bool listed = true;  // shown in UnitNames (aliases are not)
};

constexpr double kNewtonMetre = 1;
// The table: first the names written in column suffixes (no '/', so they survive as part of a
// column name such as head_ax_mps2), then the usual typographic aliases.
constexpr std::array kUnits{
    Entry{"s", Quantity::kTime, 1},
    Entry{"ms", Quantity::kTime, 1e-3},
    Entry{"us", Quantity::kTime, 1e-6},
    Entry{"m", Quantity::kLength, 1},
    Entry{"mm", Quantity::kLength, 1e-3},
    Entry{"cm", Quantity::kLength, 1e-2},
    Entry{"in", Quantity::kLength, kInch},
    Entry{"ft", Quantity::kLength, kFoot},
    Entry{"deg", Quantity::kAngle, kDegToRad},
    Entry{"rad", Quantity::kAngle, 1},
    Entry{"mps", Quantity::kVelocity, 1},
    Entry{"kmph", Quantity::kVelocity, 1000.0 / 3600.0},
    Entry{"ftps", Quantity::kVelocity, kFoot},
    Entry{"inps", Quantity::kVelocity, kInch},
    Entry{"g", Quantity::kAcceleration, kStandardGravity},
    Entry{"mps2", Quantity::kAcceleration, 1},
    Entry{"ftps2", Quantity::kAcceleration, kFoot},
    Entry{"inps2", Quantity::kAcceleration, kInch},
    Entry{"radps", Quantity::kAngularVelocity, 1},
    Entry{"degps", Quantity::kAngularVelocity, kDegToRad},
    Entry{"radps2", Quantity::kAngularAcceleration, 1},
    Entry{"degps2", Quantity::kAngularAcceleration, kDegToRad},
    Entry{"N", Quantity::kForce, 1},
    Entry{"kN", Quantity::kForce, 1e3},
    Entry{"lb", Quantity::kForce, kPoundForce},
    Entry{"lbf", Quantity::kForce, kPoundForce},
    Entry{"Nm", Quantity::kMoment, kNewtonMetre},
    Entry{"kNm", Quantity::kMoment, 1e3},
    Entry{"inlb", Quantity::kMoment, kInch* kPoundForce},
    Entry{"ftlb", Quantity::kMoment, kFoot* kPoundForce},
    Entry{"kg", Quantity::kMass, 1},
    Entry{"lbm", Quantity::kMass, kPoundMass},
    Entry{"tonne", Quantity::kMass, 1e3},  // the mass of mm-s-tonne decks (LS-DYNA)
    Entry{"gram", Quantity::kMass, 1e-3},  // "g" is the acceleration
    Entry{"Pa", Quantity::kPressure, 1},
    Entry{"kPa", Quantity::kPressure, 1e3},
    Entry{"MPa", Quantity::kPressure, 1e6},
    Entry{"psi", Quantity::kPressure, kPoundForce / (kInch * kInch)},
    Entry{"J", Quantity::kEnergy, 1},
    Entry{"kJ", Quantity::kEnergy, 1e3},
    Entry{"1", Quantity::kDimensionless, 1},
    // Aliases.
    Entry{"sec", Quantity::kTime, 1, false},
    Entry{"m/s", Quantity::kVelocity, 1, false},
    Entry{"km/h", Quantity::kVelocity, 1000.0 / 3600.0, false},
    Entry{"ft/s", Quantity::kVelocity, kFoot, false},
    Entry{"in/s", Quantity::kVelocity, kInch, false},
    Entry{"m/s^2", Quantity::kAcceleration, 1, false},
    Entry{"m/s2", Quantity::kAcceleration, 1, false},
    Entry{"m/s**2", Quantity::kAcceleration, 1, false},
    Entry{"ft/s^2", Quantity::kAcceleration, kFoot, false},
    Entry{"in/s^2", Quantity::kAcceleration, kInch, false},
    Entry{"G", Quantity::kAcceleration, kStandardGravity, false},
    Entry{"rad/s", Quantity::kAngularVelocity, 1, false},
    Entry{"deg/s", Quantity::kAngularVelocity, kDegToRad, false},
    Entry{"rad/s^2", Quantity::kAngularAcceleration, 1, false},
    Entry{"deg/s^2", Quantity::kAngularAcceleration, kDegToRad, false},
    Entry{"lbs", Quantity::kForce, kPoundForce, false},
    Entry{"N m", Quantity::kMoment, kNewtonMetre, false},
    Entry{"N.m", Quantity::kMoment, kNewtonMetre, false},
    Entry{"Nmm", Quantity::kMoment, 1e-3, false},
    Entry{"N mm", Quantity::kMoment, 1e-3, false},
    Entry{"in-lb", Quantity::kMoment, kInch* kPoundForce, false},
    Entry{"ft-lb", Quantity::kMoment, kFoot* kPoundForce, false},
    Entry{"lbf-in", Quantity::kMoment, kInch* kPoundForce, false},
    Entry{"lbf-ft", Quantity::kMoment, kFoot* kPoundForce, false},
    // ISO/TS 13499 (ISO-MME) spellings.
    Entry{"um", Quantity::kLength, 1e-6, false},
    Entry{"mm/s", Quantity::kVelocity, 1e-3, false},
    Entry{"m/(s*s)", Quantity::kAcceleration, 1, false},
    Entry{"rad/(s*s)", Quantity::kAngularAcceleration, 1, false},
    Entry{"deg/(s*s)", Quantity::kAngularAcceleration, kDegToRad, false},
    Entry{"N*m", Quantity::kMoment, kNewtonMetre, false},
    Entry{"kN m", Quantity::kMoment, 1e3, false},
    Entry{"kN*m", Quantity::kMoment, 1e3, false},
    Entry{"", Quantity::kDimensionless, 1, false},
    Entry{"none", Quantity::kDimensionless, 1, false},
};

std::optional<double> OfQuantity(std::string_view unit, Quantity q) {
  const auto u = ParseUnit(unit);
  if (!u || u->quantity != q) return std::nullopt;
  return u->to_si;
}

}  // namespace

std::string_view SiUnit(Quantity q) {
  switch (q) {
    case Quantity::kTime:
      return "s";
    case Quantity::kLength:
      return "m";
    case Quantity::kAngle:
      return "rad";
    case Quantity::kVelocity:
      return "m/s";
    case Quantity::kAcceleration:
      return "m/s^2";
    case Quantity::kAngularVelocity:
      return "rad/s";
    case Quantity::kAngularAcceleration:
      return "rad/s^2";
    case Quantity::kForce:
      return "N";
    case Quantity::kMoment:
      return "N m";
    case Quantity::kMass:
      return "kg";
    case Quantity::kPressure:
      return "Pa";
    case Quantity::kEnergy:
      return "J";
    case Quantity::kDimensionless:
      return "1";
  }
  return "1";
}

std::string_view QuantityName(Quantity q) {
  switch (q) {
    case Quantity::kTime:
      return "time";
    case Quantity::kLength:
      return "length";
    case Quantity::kAngle:
      return "angle";
    case Quantity::kVelocity:
      return "velocity";
    case Quantity::kAcceleration:
      return "acceleration";
    case Quantity::kAngularVelocity:
      return "angular velocity";
    case Quantity::kAngularAcceleration:
      return "angular acceleration";
    case Quantity::kForce:
      return "force";
    case Quantity::kMoment:
      return "moment";
    case Quantity::kMass:
      return "mass";
    case Quantity::kPressure:
      return "pressure";
    case Quantity::kEnergy:
      return "energy";
    case Quantity::kDimensionless:
      return "dimensionless";
  }
  return "dimensionless";
}

std::optional<Unit> ParseUnit(std::string_view name) {
  for (const Entry& e : kUnits)
    if (e.name == name) return Unit{e.quantity, e.to_si};
  return std::nullopt;
}

std::string UnitNames(Quantity q) {
  std::string out;
  for (const Entry& e : kUnits)
    if (e.quantity == q && e.listed) out += (out.empty() ? "" : ", ") + std::string(e.name);
  return out;
}

std::optional<double> LengthToMetres(std::string_view unit) {
  if (unit == "us") return std::nullopt;
  return OfQuantity(unit, Quantity::kLength);
}
std::optional<double> TimeToSeconds(std::string_view unit) {
  // Pose and channel files name time s or ms only (a column suffix "sec" is not a time unit
  // there); ParseUnit knows the rest.
  if (unit != "s" && unit != "ms") return std::nullopt;
  return OfQuantity(unit, Quantity::kTime);
}
std::optional<double> AngleToRadians(std::string_view unit) {
  return OfQuantity(unit, Quantity::kAngle);
}

std::string_view LengthUnitNames() { return "m, mm, cm, in, ft"; }
std::string_view TimeUnitNames() { return "s, ms"; }
std::string_view AngleUnitNames() { return "deg, rad"; }

}  // namespace crashreel
