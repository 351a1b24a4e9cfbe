// HIC36 of a 200 ms record at 10 kHz: crashreel's pruned exact search against the exhaustive
// search over every window (start, end) within 36 ms, measured in the same run. Prints the
// median of several runs of each and checks that both give the same window.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "sim/injury/hic.hpp"

namespace {

using crashreel::injury::HicResult;

// Every start sample, every end sample within the window, the trapezoid integral accumulated
// along the row, HIC by pow.
HicResult Exhaustive(const std::vector<double>& t, const std::vector<double>& a, double window) {
  HicResult best;
  for (std::size_t i = 0; i < t.size(); ++i) {
    double integral = 0;
    for (std::size_t j = i + 1; j < t.size() && t[j] - t[i] <= window * (1 + 1e-9); ++j) {
      integral += 0.5 * (a[j] + a[j - 1]) * (t[j] - t[j - 1]);
      if (integral <= 0) continue;
      const double dt = t[j] - t[i];
      const double hic = dt * std::pow(integral / dt, 2.5);
      if (hic > best.hic) best = {hic, t[i], t[j], true};
    }
  }
  return best;
}

template <typename F>
double MedianMs(int runs, F&& f) {
  std::vector<double> ms;
  for (int r = 0; r < runs; ++r) {
    const auto start = std::chrono::steady_clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

}  // namespace

int main() {
  // A sled-test head channel: a 20 g body pulse over 120 ms, a 12 ms 90 g head strike at
  // 95 ms, a rebound, and 2 g noise (fixed seed).
  constexpr double kPi = 3.14159265358979323846;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 2);
  std::vector<double> t, a;
  for (int k = 0; k <= 2000; ++k) {
    const double s = k * 1e-4;
    double v = 0;
    if (s > 0.02 && s < 0.14) v += 20 * std::sin(kPi * (s - 0.02) / 0.12);
    if (s > 0.095 && s < 0.107) v += 90 * std::sin(kPi * (s - 0.095) / 0.012);
    if (s > 0.107 && s < 0.125) v -= 15 * std::sin(kPi * (s - 0.107) / 0.018);
    t.push_back(s);
    a.push_back(v + noise(rng));
  }
  crashreel::injury::HicOptions options;
  options.window = crashreel::injury::kHic36Window;
  HicResult fast, slow;
  volatile double sink = 0;
  const double fast_ms = MedianMs(101, [&] {
    fast = crashreel::injury::Hic(t, a, options);
    sink = sink + fast.hic;
  });
  const double slow_ms = MedianMs(11, [&] {
    slow = Exhaustive(t, a, options.window);
    sink = sink + slow.hic;
  });
  const bool same =
      fast.t1 == slow.t1 && fast.t2 == slow.t2 && std::abs(fast.hic - slow.hic) <= 1e-12 * slow.hic;
  std::printf("HIC36, 200 ms at 10 kHz (%zu samples, 361-sample window)\n", t.size());
  std::printf("  crashreel (pruned, exact): %9.4f ms  HIC %.6f on [%.4f, %.4f] s\n", fast_ms,
              fast.hic, fast.t1, fast.t2);
  std::printf("  exhaustive O(N W):         %9.4f ms  HIC %.6f on [%.4f, %.4f] s\n", slow_ms,
              slow.hic, slow.t1, slow.t2);
  std::printf("  speed-up %.0fx, same window: %s\n", slow_ms / fast_ms, same ? "yes" : "NO");
  return same ? 0 : 1;
}
