#pragma once
/// @file
/// Wall and CPU time of a piece of work, medians of several runs: the benchmarks' one timer. On
/// a shared machine the CPU time (user + system of this process) is the steadier figure.

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <vector>

namespace crashreel::bench {

inline double CpuMs() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto ms = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_usec) / 1e3;
  };
  return ms(u.ru_utime) + ms(u.ru_stime);
}

struct Timing {
  double wall_ms, cpu_ms;  // medians
};

template <typename F>
Timing Median(int runs, F&& f) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < runs; ++r) {
    const double c0 = CpuMs();
    const auto start = std::chrono::steady_clock::now();
    f();
    wall.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
    cpu.push_back(CpuMs() - c0);
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

}  // namespace crashreel::bench
