#include "sim/injury/padding.hpp"

#include <cmath>

#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel::injury {
namespace {

// x* with tan x = 5x/3 on (0, pi/2): the half-width of the best window in units of pi / (2 T).
double BestHalfSineX() {
  static const double x = [] {
    double lo = 0.5, hi = 1.5;
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      (std::tan(mid) < 5 * mid / 3 ? lo : hi) = mid;
    }
    return lo;
  }();
  return x;
}

}  // namespace

double HalfSineHicWindowFraction() { return 2 * BestHalfSineX() / kPi; }

double HalfSineHic(double amplitude_g, double duration, double window) {
  CRASHREEL_ASSERT(duration > 0 && window > 0);
  if (amplitude_g <= 0) return 0;
  // A centred window of width w = 2 x T / pi has mean A sin(x) / x, so
  //   HIC(x) = A^2.5 (2 T / pi) x^-1.5 sin(x)^2.5, increasing up to x*.
  const double x = std::min(BestHalfSineX(), kPi * window / (2 * duration));
  return std::pow(amplitude_g, 2.5) * (2 * duration / kPi) * std::pow(x, -1.5) *
         std::pow(std::sin(x), 2.5);
}

PaddingImpact PaddingResponse(double mass, double stiffness, double speed, double window) {
  CRASHREEL_ASSERT(mass > 0 && stiffness > 0 && speed >= 0);
  const double w = std::sqrt(stiffness / mass);
  PaddingImpact r;
  r.peak_g = speed * w / kStandardGravity;
  r.duration = kPi / w;
  r.max_crush = speed / w;
  r.hic = HalfSineHic(r.peak_g, r.duration, window);
  return r;
}

double AllowableStiffness(double mass, double speed, double hic_limit, double window) {
  CRASHREEL_ASSERT(mass > 0 && speed > 0 && hic_limit > 0);
  // Unlimited: HIC = c pi v^2.5 w^1.5 / g^2.5 with c = HalfSineHic(1, 1).
  const double c = HalfSineHic(1, 1);
  const double w = std::pow(
      hic_limit * std::pow(kStandardGravity, 2.5) / (c * kPi * std::pow(speed, 2.5)), 2.0 / 3.0);
  const double k_unlimited = mass * w * w;
  if (std::isinf(window) ||
      PaddingResponse(mass, k_unlimited, speed).duration * HalfSineHicWindowFraction() <= window)
    return k_unlimited;
  // The window binds: a shorter window lowers HIC, so the allowable k is larger. Bisect on
  // log k.
  double lo = std::log(k_unlimited), hi = lo + 1;
  while (PaddingResponse(mass, std::exp(hi), speed, window).hic < hic_limit) hi += 1;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * std::abs(hi); ++it) {
    const double mid = 0.5 * (lo + hi);
    (PaddingResponse(mass, std::exp(mid), speed, window).hic < hic_limit ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

PaddingVerdict CheckPadding(const Padding& padding, double mass, double speed, double hic_limit,
                            double window) {
  PaddingVerdict v;
  v.impact = PaddingResponse(mass, padding.stiffness, speed, window);
  v.bottoms_out = v.impact.max_crush > padding.thickness;
  v.hic_pass = v.impact.hic <= hic_limit;
  v.pass = v.hic_pass && !v.bottoms_out;
  return v;
}

}  // namespace crashreel::injury
