#include "sim/injury/criteria.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "sim/kinematics/error.hpp"

namespace crashreel::injury {
namespace {

void CheckSignal(std::span<const double> t, std::span<const double> a) {
  CRASHREEL_ASSERT(t.size() == a.size() && t.size() >= 2);
}

// Mean of x^2.5 over [lo, hi] for 0 <= lo, hi: the divided difference of x^3.5 / 3.5, by its
// series about the midpoint when the ends are close (the closed form cancels there).
double MeanPow25(double lo, double hi) {
  const double m = 0.5 * (lo + hi), d = 0.5 * std::abs(hi - lo);
  if (d <= 1e-3 * m || d == 0) {
    // f(m) + f''(m) d^2 / 6 + f''''(m) d^4 / 120 with f = x^2.5
    if (m == 0) return 0;
    return std::pow(m, 2.5) + 3.75 * std::sqrt(m) * d * d / 6 -
           0.9375 * std::pow(m, -1.5) * d * d * d * d / 120;
  }
  return (std::pow(hi, 3.5) - std::pow(lo, 3.5)) / (3.5 * (hi - lo));
}

}  // namespace

double SeverityIndex(std::span<const double> t, std::span<const double> a) {
  CheckSignal(t, a);
  double si = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double h = t[k] - t[k - 1], a0 = a[k - 1], a1 = a[k];
    if (a0 >= 0 && a1 >= 0) {
      si += h * MeanPow25(a0, a1);
    } else if (a0 > 0 || a1 > 0) {
      // Only the part above zero: a linear piece from 0 to the positive end.
      const double top = std::max(a0, a1);
      const double part = h * top / (top - std::min(a0, a1));
      si += part * MeanPow25(0, top);
    }
  }
  return si;
}

double ClipCumulative(std::span<const double> t, std::span<const double> a, double duration) {
  CheckSignal(t, a);
  if (t.back() - t.front() < duration)
    throw Error("the record (" + std::to_string(t.back() - t.front()) +
                " s) is shorter than the clip duration " + std::to_string(duration) + " s");
  // Time at or above a level L, summed over the linear pieces; piecewise linear in L between
  // sample values, so it is exact to bracket between sorted sample values and interpolate.
  // Time above a level L, summed over the linear pieces. Between consecutive sample values it
  // is linear in L, so bracketing between sorted sample values and interpolating is exact.
  // `at_or_above` counts flat pieces at L; the limit from above L does not.
  auto time_above = [&](double level, bool at_or_above) {
    double total = 0;
    for (std::size_t k = 1; k < t.size(); ++k) {
      const double h = t[k] - t[k - 1];
      const double lo = std::min(a[k - 1], a[k]), hi = std::max(a[k - 1], a[k]);
      if (lo > level || (at_or_above && lo >= level))
        total += h;
      else if (hi > level)
        total += h * (hi - level) / (hi - lo);
    }
    return total;
  };
  std::vector<double> levels(a.begin(), a.end());
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  // The lowest sample value has the whole record (>= duration) at or above it.
  std::size_t lo = 0, hi = levels.size() - 1;
  if (time_above(levels[hi], true) >= duration) return levels[hi];
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (time_above(levels[mid], true) >= duration ? lo : hi) = mid;
  }
  const double tl = time_above(levels[lo], false), th = time_above(levels[hi], true);
  if (tl <= duration) return levels[lo];
  return levels[lo] + (levels[hi] - levels[lo]) * (tl - duration) / (tl - th);
}

double ClipContinuous(std::span<const double> t, std::span<const double> a, double duration) {
  CheckSignal(t, a);
  const std::size_t n = t.size();
  const double t_last = t.back() - duration;
  if (t_last < t.front())
    throw Error("the record (" + std::to_string(t.back() - t.front()) +
                " s) is shorter than the clip duration " + std::to_string(duration) + " s");
  // The segment holding time s (index of its right sample), searching forward from a hint.
  auto segment = [&](double s, std::size_t hint) {
    std::size_t k = std::max<std::size_t>(hint, 1);
    while (k + 1 < n && t[k] < s) ++k;
    return k;
  };
  auto value = [&](std::size_t k, double s) {
    return a[k - 1] + (a[k] - a[k - 1]) * (s - t[k - 1]) / (t[k] - t[k - 1]);
  };
  // Minimum on [s, s + duration]: both ends and the samples strictly inside.
  auto window_min = [&](double s, std::size_t ks, std::size_t ke) {
    const double e = s + duration;
    double m = std::min(value(ks, s), value(ke, e));
    for (std::size_t k = ks; k < ke; ++k)
      if (t[k] > s && t[k] < e) m = std::min(m, a[k]);
    return m;
  };
  // Between consecutive starts where either end meets a sample, both ends move along fixed
  // pieces, so the window minimum is the minimum of two linear functions and a constant: its
  // maximum lies at an interval end or where the two ends' values cross.
  std::vector<double> starts;
  starts.reserve(2 * n);
  for (std::size_t k = 0; k < n; ++k) {
    if (t[k] <= t_last) starts.push_back(t[k]);
    const double s = t[k] - duration;
    if (s >= t.front() && s <= t_last) starts.push_back(s);
  }
  starts.push_back(t_last);
  std::sort(starts.begin(), starts.end());
  double best = -std::numeric_limits<double>::infinity();
  std::size_t ks = 1, ke = 1;
  for (std::size_t c = 0; c < starts.size(); ++c) {
    const double s = starts[c];
    ks = segment(s, ks);
    ke = segment(s + duration, ke);
    best = std::max(best, window_min(s, ks, ke));
    if (c + 1 == starts.size() || !(starts[c + 1] > s)) continue;
    // Crossing of the two ends inside (s, next): pieces chosen at the interval's midpoint.
    const double mid = 0.5 * (s + starts[c + 1]);
    const std::size_t ms = segment(mid, ks), me = segment(mid + duration, ke);
    const double slope_s = (a[ms] - a[ms - 1]) / (t[ms] - t[ms - 1]);
    const double slope_e = (a[me] - a[me - 1]) / (t[me] - t[me - 1]);
    if (slope_s == slope_e) continue;
    // value(ms, x) == value(me, x + duration)
    const double x =
        (a[me - 1] + slope_e * (duration - t[me - 1]) - a[ms - 1] + slope_s * t[ms - 1]) /
        (slope_s - slope_e);
    if (x > s && x < starts[c + 1]) best = std::max(best, window_min(x, ms, me));
  }
  return best;
}

DriResult Dri(std::span<const double> t, std::span<const double> a, double omega, double zeta) {
  CheckSignal(t, a);
  CRASHREEL_ASSERT(omega > 0 && zeta > 0 && zeta < 1);
  const double w2 = omega * omega, sigma = zeta * omega;
  const double wd = omega * std::sqrt(1 - zeta * zeta);
  // State after time h of the homogeneous solution y'' + 2 sigma y' + w2 y = 0.
  auto free = [&](double y, double v, double h, double* y1, double* v1) {
    const double e = std::exp(-sigma * h), c = std::cos(wd * h), s = std::sin(wd * h);
    *y1 = e * (y * c + (v + sigma * y) / wd * s);
    *v1 = e * (v * c - (sigma * v + w2 * y) / wd * s);
  };
  // Over one interval the input is u0 + slope * tau; the particular solution is linear,
  // x_p = alpha + beta tau with beta = slope / w2, alpha = (u0 - 2 sigma beta) / w2.
  auto step = [&](double x, double v, double u0, double slope, double h, double* x1, double* v1) {
    const double beta = slope / w2, alpha = (u0 - 2 * sigma * beta) / w2;
    double y, yv;
    free(x - alpha, v - beta, h, &y, &yv);
    *x1 = y + alpha + beta * h;
    *v1 = yv + beta;
  };
  DriResult r;
  double x = 0, v = 0, x_max = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double h = t[k] - t[k - 1], slope = (a[k] - a[k - 1]) / h;
    double x1, v1;
    step(x, v, a[k - 1], slope, h, &x1, &v1);
    if (x1 > x_max) x_max = x1, r.time = t[k];
    if (v > 0 && v1 < 0) {
      // A maximum inside the interval: bisect on x' = 0 (x' is smooth and changes sign once
      // over an interval much shorter than the period).
      double lo = 0, hi = h;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        double xm, vm;
        step(x, v, a[k - 1], slope, mid, &xm, &vm);
        (vm > 0 ? lo : hi) = mid;
      }
      double xm, vm;
      step(x, v, a[k - 1], slope, lo, &xm, &vm);
      if (xm > x_max) x_max = xm, r.time = t[k - 1] + lo;
    }
    x = x1, v = v1;
  }
  r.dri = w2 * x_max;
  return r;
}

}  // namespace crashreel::injury
