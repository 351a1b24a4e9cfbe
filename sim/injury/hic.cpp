#include "sim/injury/hic.hpp"

#include <cmath>
#include <deque>
#include <string>
#include <vector>

#include "sim/kinematics/error.hpp"

namespace crashreel::injury {
namespace {

// The piecewise-linear signal clipped to [from, to] (interpolated ends), with its trapezoid
// prefix integral.
struct Clipped {
  std::vector<double> t, a, p;
};

double Lerp(std::span<const double> t, std::span<const double> a, double at) {
  std::size_t k = 1;
  while (k + 1 < t.size() && t[k] < at) ++k;
  const double s = (at - t[k - 1]) / (t[k] - t[k - 1]);
  return a[k - 1] + s * (a[k] - a[k - 1]);
}

Clipped Clip(std::span<const double> t, std::span<const double> a, const HicOptions& o) {
  const double lo = o.from ? *o.from : t.front();
  const double hi = o.to ? *o.to : t.back();
  if (!(lo < hi))
    throw Error("HIC interval " + std::to_string(lo) + " .. " + std::to_string(hi) + " s is empty");
  if (lo < t.front() || hi > t.back())
    throw Error("HIC interval " + std::to_string(lo) + " .. " + std::to_string(hi) +
                " s is outside the record (" + std::to_string(t.front()) + " .. " +
                std::to_string(t.back()) + " s)");
  Clipped c;
  c.t.reserve(t.size());
  c.a.reserve(t.size());
  if (lo > t.front()) c.t.push_back(lo), c.a.push_back(Lerp(t, a, lo));
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= lo && t[k] <= hi && (c.t.empty() || t[k] > c.t.back()))
      c.t.push_back(t[k]), c.a.push_back(a[k]);
  if (hi > c.t.back()) c.t.push_back(hi), c.a.push_back(Lerp(t, a, hi));
  c.p.resize(c.t.size());
  c.p[0] = 0;
  for (std::size_t k = 1; k < c.t.size(); ++k)
    c.p[k] = c.p[k - 1] + 0.5 * (c.a[k] + c.a[k - 1]) * (c.t[k] - c.t[k - 1]);
  return c;
}

// Sliding maximum over an index window whose two ends only move forward.
class SlidingMax {
 public:
  explicit SlidingMax(const std::vector<double>& v) : v_(v) {}
  void Push(std::size_t k) {
    while (!q_.empty() && v_[q_.back()] <= v_[k]) q_.pop_back();
    q_.push_back(k);
  }
  void PopBefore(std::size_t k) {
    while (!q_.empty() && q_.front() < k) q_.pop_front();
  }
  bool Empty() const { return q_.empty(); }
  double Max() const { return v_[q_.front()]; }

 private:
  const std::vector<double>& v_;
  std::deque<std::size_t> q_;
};

}  // namespace

double HicOfWindow(std::span<const double> t, std::span<const double> a, std::size_t i,
                   std::size_t j) {
  CRASHREEL_ASSERT(i < j && j < t.size() && t.size() == a.size());
  double integral = 0;
  for (std::size_t k = i + 1; k <= j; ++k) integral += 0.5 * (a[k] + a[k - 1]) * (t[k] - t[k - 1]);
  const double dt = t[j] - t[i];
  return integral > 0 ? dt * std::pow(integral / dt, 2.5) : 0.0;
}

HicResult Hic(std::span<const double> t_in, std::span<const double> a_in, const HicOptions& o) {
  CRASHREEL_ASSERT(t_in.size() == a_in.size() && t_in.size() >= 2);
  CRASHREEL_ASSERT(o.window > 0);
  const Clipped c = Clip(t_in, a_in, o);
  const std::vector<double>& t = c.t;
  const std::vector<double>& a = c.a;
  const std::vector<double>& p = c.p;
  const std::size_t n = t.size();
  const double limit = std::isinf(o.window) ? o.window : o.window * (1 + 1e-9);

  // last[i]: the last end sample of a window starting at i.
  std::vector<std::size_t> last(n);
  for (std::size_t i = 0, j = 0; i < n; ++i) {
    if (j < i) j = i;
    while (j + 1 < n && t[j + 1] - t[i] <= limit) ++j;
    last[i] = j;
  }

  // Work with F = HIC^2 = dP^5 / dt^3 (no powers in the inner loop). For a start i, every end j
  // in range has dP = P[j] - P[i] <= M_i := max_j P[j] - P[i], and, the piecewise-linear
  // signal being at most A_i := max a[i..last[i]], dP <= A_i dt. So for dP > 0:
  //   F = dP^5 / dt^3 <= dP^5 (A_i / dP)^3 = dP^2 A_i^3 <= M_i^2 A_i^3 = bound_i.
  // A start whose bound cannot beat the best window so far is skipped: the result is the one
  // of the exhaustive search. Both maxima slide with the window (monotone deques, O(N)).
  std::vector<double> bound(n, -1);
  SlidingMax max_p(p), max_a(a);
  for (std::size_t i = 0, pushed = 0; i + 1 < n; ++i) {
    while (pushed <= last[i]) max_p.Push(pushed), max_a.Push(pushed), ++pushed;
    max_a.PopBefore(i);
    max_p.PopBefore(i + 1);
    if (max_p.Empty()) continue;
    const double m = max_p.Max() - p[i];
    const double peak = max_a.Max();
    if (m > 0 && peak > 0) bound[i] = m * m * peak * peak * peak;
  }

  double best = 0;  // F of the best window
  std::size_t best_i = 0, best_j = 0;
  auto row = [&](std::size_t i) {
    const double pi = p[i], ti = t[i];
    for (std::size_t j = i + 1; j <= last[i]; ++j) {
      const double d = p[j] - pi;
      if (d <= 0) continue;
      const double dt = t[j] - ti;
      const double d2 = d * d;
      if (d2 * d2 * d > best * (dt * dt * dt)) {
        best = d2 * d2 * d / (dt * dt * dt);
        best_i = i, best_j = j;
      }
    }
  };
  // Seed with the most promising start, then visit the rest in order. The slack keeps a start
  // whose bound ties the best within rounding.
  std::size_t seed = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (bound[i] > bound[seed]) seed = i;
  if (bound[seed] <= 0) return {};
  row(seed);
  for (std::size_t i = 0; i + 1 < n; ++i)
    if (i != seed && bound[i] > 0 && bound[i] * (1 + 1e-9) >= best) row(i);

  HicResult r;
  if (best_j == 0) return r;
  r.found = true;
  r.t1 = t[best_i];
  r.t2 = t[best_j];
  const double dt = r.t2 - r.t1;
  r.hic = dt * std::pow((p[best_j] - p[best_i]) / dt, 2.5);
  return r;
}

}  // namespace crashreel::injury
