// Wall time of the 200 ms FAR 25.562 Test 2 run (lap belt, seat row ahead at 35 in), median of
// several runs on one thread: build/crashreel-sim-bench [RUNS].
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "sim/dynamics/simulation.hpp"

int main(int argc, char** argv) {
  using namespace crashreel::dynamics;
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  SimulationConfig c;
  const NamedPulse* row = FindNamedPulse("far25-562-test2");
  c.sled.pulse =
      Pulse::IdealTriangle(row->delta_v_ft_s * 12 * kInch, row->peak_g, row->time_to_peak_s);
  c.sled.initial_speed = row->delta_v_ft_s * 12 * kInch;
  std::vector<double> seconds;
  std::size_t samples = 0;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const RunResult r = Simulate(c);
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    samples = r.channel_times.size();
  }
  std::sort(seconds.begin(), seconds.end());
  std::printf(
      "FAR 25.562 Test 2, 200 ms at 0.1 ms RK4 (+%.0f ms settling), %zu channel samples: median "
      "%.3f s, min %.3f s, max %.3f s over %d runs\n",
      c.settle * 1000, samples, seconds[seconds.size() / 2], seconds.front(), seconds.back(), runs);
}
