#include "sim/injury/cfc.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel::injury {

CfcCoefficients CfcDesign(double cfc, double dt, CfcConstant constant) {
  CRASHREEL_ASSERT(cfc > 0 && dt > 0);
  const double factor = constant == CfcConstant::kSaeJ211 ? 2.0775 : 1.25 * 5.0 / 3.0;
  const double wd = 2 * kPi * cfc * factor;
  const double half = wd * dt / 2;
  const double wa = std::sin(half) / std::cos(half);
  if (!(half < kPi / 2) || !(wa > 0) || !std::isfinite(wa))
    throw Error("CFC " + std::to_string(static_cast<int>(cfc)) + " needs a sample rate above " +
                std::to_string(2 * cfc * factor) + " Hz (data at " + std::to_string(1 / dt) +
                " Hz)");
  const double r2 = std::sqrt(2.0);
  const double d = 1 + r2 * wa + wa * wa;
  CfcCoefficients c;
  c.a0 = wa * wa / d;
  c.a1 = 2 * c.a0;
  c.a2 = c.a0;
  c.b1 = -2 * (wa * wa - 1) / d;
  c.b2 = (-1 + r2 * wa - wa * wa) / d;
  return c;
}

namespace {

void Pass(const CfcCoefficients& c, std::vector<double>* v, bool settled) {
  std::vector<double>& x = *v;
  if (x.empty()) return;
  // With padding the state starts at the first value (the filter's DC gain is 1), which the
  // padding has made a settled start anyway; without it the state is zero (Appendix C).
  double x1 = settled ? x[0] : 0, x2 = x1, y1 = x1, y2 = x1;
  for (double& xt : x) {
    const double y = c.a0 * xt + c.a1 * x1 + c.a2 * x2 + c.b1 * y1 + c.b2 * y2;
    x2 = x1, x1 = xt, y2 = y1, y1 = y;
    xt = y;
  }
}

}  // namespace

std::vector<double> CfcFilter(std::span<const double> x, double dt, double cfc,
                              const CfcOptions& o) {
  const CfcCoefficients c = CfcDesign(cfc, dt, o.constant);
  const std::size_t n = x.size();
  if (n == 0) return {};
  std::size_t pad = 0;
  if (o.padding == CfcPadding::kReflect) {
    // Time constant of the 2-pole section: 1 / (zeta w_d) with zeta = 1/sqrt(2).
    const double factor = o.constant == CfcConstant::kSaeJ211 ? 2.0775 : 1.25 * 5.0 / 3.0;
    const double tau = std::sqrt(2.0) / (2 * kPi * cfc * factor);
    pad = std::min(n - 1, static_cast<std::size_t>(std::ceil(10 * tau / dt)));
  }
  std::vector<double> v;
  v.reserve(n + 2 * pad);
  for (std::size_t k = pad; k >= 1; --k) v.push_back(2 * x[0] - x[k]);
  v.insert(v.end(), x.begin(), x.end());
  for (std::size_t k = 1; k <= pad; ++k) v.push_back(2 * x[n - 1] - x[n - 1 - k]);
  const bool settled = o.padding == CfcPadding::kReflect;
  Pass(c, &v, settled);
  std::reverse(v.begin(), v.end());
  Pass(c, &v, settled);
  std::reverse(v.begin(), v.end());
  return {v.begin() + static_cast<std::ptrdiff_t>(pad),
          v.begin() + static_cast<std::ptrdiff_t>(pad + n)};
}

double UniformInterval(std::span<const double> t, const char* what) {
  CRASHREEL_ASSERT(t.size() >= 2);
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  for (std::size_t k = 1; k < t.size(); ++k)
    if (std::abs(t[k] - t[k - 1] - dt) > 1e-4 * dt)
      throw Error(std::string(what) + " needs uniformly sampled data; the interval at t = " +
                  std::to_string(t[k - 1]) + " s is " + std::to_string(t[k] - t[k - 1]) +
                  " s, the mean " + std::to_string(dt) + " s");
  return dt;
}

std::vector<double> Resultant(std::span<const std::span<const double>> components) {
  CRASHREEL_ASSERT(!components.empty());
  const std::size_t n = components[0].size();
  std::vector<double> r(n, 0.0);
  for (const auto& c : components) {
    CRASHREEL_ASSERT(c.size() == n);
    for (std::size_t k = 0; k < n; ++k) r[k] += c[k] * c[k];
  }
  for (double& v : r) v = std::sqrt(v);
  return r;
}

}  // namespace crashreel::injury
