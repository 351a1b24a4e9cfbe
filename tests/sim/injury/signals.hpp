#pragma once
// Sampled test signals and HIC options shared by the injury test files.

#include <cmath>
#include <functional>
#include <optional>
#include <vector>

#include "sim/injury/hic.hpp"

namespace crashreel::injury::test {

struct Sampled {
  std::vector<double> t, a;
};

/// f sampled at t0, t0 + dt, ... t1.
inline Sampled Sample(double t0, double t1, double dt, const std::function<double(double)>& f) {
  Sampled s;
  const auto n = static_cast<int>(std::llround((t1 - t0) / dt));
  for (int k = 0; k <= n; ++k) {
    s.t.push_back(t0 + k * dt);
    s.a.push_back(f(s.t.back()));
  }
  return s;
}

inline HicOptions W(double window, std::optional<double> from = {}, std::optional<double> to = {}) {
  HicOptions o;
  o.window = window;
  o.from = from;
  o.to = to;
  return o;
}

}  // namespace crashreel::injury::test
