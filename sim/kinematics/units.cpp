#include "sim/kinematics/units.hpp"

namespace crashreel {

std::optional<double> LengthToMetres(std::string_view unit) {
  if (unit == "m") return 1.0;
  if (unit == "mm") return 1e-3;
  if (unit == "cm") return 1e-2;
  if (unit == "in") return 0.0254;  // exact by definition (1959)
  if (unit == "ft") return 0.3048;
  return std::nullopt;
}

std::optional<double> TimeToSeconds(std::string_view unit) {
  if (unit == "s") return 1.0;
  if (unit == "ms") return 1e-3;
  return std::nullopt;
}

std::optional<double> AngleToRadians(std::string_view unit) {
  if (unit == "deg") return kDegToRad;
  if (unit == "rad") return 1.0;
  return std::nullopt;
}

std::string_view LengthUnitNames() { return "m, mm, cm, in, ft"; }
std::string_view TimeUnitNames() { return "s, ms"; }
std::string_view AngleUnitNames() { return "deg, rad"; }

}  // namespace crashreel
