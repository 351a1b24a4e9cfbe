// Loading a 10-minute, 200-marker C3D file (100 Hz: 60,000 frames) with crashreel's reader,
// against reading the same file's bytes (through a 1 MiB buffer), measured in the same run: medians
// of several runs, float and integer storage, Intel and DEC processors. Also the memory of the
// points (Eigen::Vector3d per sample) and the process's peak resident size.
//   build/crashreel-c3d-bench [DIR [RUNS]]   (files written to DIR, default /tmp, then removed)
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "io/c3d.hpp"
#include "tools/bench/timing.hpp"
#include "tools/crashreel/heap.hpp"

namespace {

using namespace crashreel;

using bench::Median;
using bench::Timing;

// The file's bytes read through one 1 MiB buffer (the cost of the I/O alone, from the page
// cache: no memory to fault in), summed so that the reads cannot be left out.
std::size_t ReadBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> buffer(std::size_t{1} << 20);
  std::size_t sum = 0;
  while (in.read(buffer.data(), static_cast<std::streamsize>(buffer.size())) || in.gcount() > 0) {
    const auto n = static_cast<std::size_t>(in.gcount());
    for (std::size_t i = 0; i < n; i += 4096) sum += static_cast<unsigned char>(buffer[i]);
    sum += n;
  }
  return sum;
}

double PeakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

}  // namespace

int main(int argc, char** argv) {
  crashreel::ConfigureHeap();  // as crashreel's main, so that the reads compare
  const std::filesystem::path dir = argc > 1 ? argv[1] : "/tmp";
  const std::size_t markers = 200, frames = 60000;
  const double rate = 100;
  // Markers on smooth paths (a sled-test's slow swing) with a few gaps.
  const auto time = TimeBase::Uniform(0, 1 / rate, frames);
  std::vector<PointTrack> points(markers);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < markers; ++i) {
    points[i].name = "M" + std::to_string(i + 1);
    points[i].time = time;
    points[i].positions.resize(frames);
    const Eigen::Vector3d centre(u(rng), u(rng), u(rng)), swing(u(rng), u(rng), u(rng));
    for (std::size_t k = 0; k < frames; ++k) {
      const double t = time->times[k];
      points[i].positions[k] = centre + 0.2 * swing * std::sin(0.5 * t + static_cast<double>(i));
      if ((k + 13 * i) % 997 == 0) points[i].positions[k] = Eigen::Vector3d::Constant(std::nan(""));
    }
  }
  const double points_mb =
      static_cast<double>(markers * frames * sizeof(Eigen::Vector3d)) / (1024.0 * 1024.0);
  std::printf(
      "c3d bench: %zu markers x %zu frames (%.0f s at %.0f Hz); points in memory %.0f MiB "
      "(Eigen::Vector3d per sample)\n",
      markers, frames, static_cast<double>(frames) / rate, rate, points_mb);
  const int runs = argc > 2 ? std::atoi(argv[2]) : 5;
  // A second baseline: the points' memory alone, allocated and written once (what any reader
  // that fills PointTrack::positions must pay).
  const Timing alloc = Median(runs, [&] {
    std::vector<std::vector<Eigen::Vector3d>> memory(markers);
    for (auto& m : memory) {
      m.resize(frames);
      for (std::size_t k = 0; k < frames; ++k)
        m[k] = Eigen::Vector3d::Constant(static_cast<double>(k));
    }
  });
  // The same memory as ReadC3d takes it: one BulkArena (huge pages where the kernel gives them).
  const Timing bulk = Median(runs, [&] {
    const auto arena = std::make_shared<BulkArena>(markers * frames * sizeof(Eigen::Vector3d));
    std::vector<PointPositions> memory(markers);
    for (auto& m : memory) {
      m = PointPositions(BulkAllocator<Eigen::Vector3d>(arena));
      m.resize(frames);
      for (std::size_t k = 0; k < frames; ++k)
        m[k] = Eigen::Vector3d::Constant(static_cast<double>(k));
    }
  });
  std::printf(
      "  allocate and fill the points' memory: a vector per marker %.0f ms (cpu %.0f), one "
      "BulkArena %.0f ms (cpu %.0f)\n",
      alloc.wall_ms, alloc.cpu_ms, bulk.wall_ms, bulk.cpu_ms);
  struct Case {
    const char* name;
    C3dProcessor processor;
    C3dStorage storage;
  };
  const Case cases[] = {{"Intel float", C3dProcessor::kIntel, C3dStorage::kFloat},
                        {"Intel integer", C3dProcessor::kIntel, C3dStorage::kInteger},
                        {"DEC float", C3dProcessor::kDec, C3dStorage::kFloat},
                        {"MIPS float", C3dProcessor::kMips, C3dStorage::kFloat}};
  for (const Case& c : cases) {
    const auto path = dir / ("crashreel-c3d-bench-" + std::to_string(::getpid()) + ".c3d");
    WriteC3d(points, {}, path, {.processor = c.processor, .storage = c.storage});
    const double mb = static_cast<double>(std::filesystem::file_size(path)) / (1024.0 * 1024.0);
    std::size_t sink = 0;
    const Timing bytes = Median(runs, [&] { sink += ReadBytes(path); });
    std::size_t valid = 0;
    const Timing read = Median(runs, [&] {
      const Run run = ReadC3d(path);
      valid = 0;
      for (const PointTrack& p : run.points)
        for (std::size_t k = 0; k < p.positions.size(); ++k) valid += p.Valid(k);
    });
    std::filesystem::remove(path);
    std::printf(
        "  %-14s %4.0f MiB file: read bytes %6.0f ms (cpu %5.0f), ReadC3d %6.0f ms (cpu "
        "%5.0f): %.2fx the bytes (cpu %.2fx); %zu valid samples%s\n",
        c.name, mb, bytes.wall_ms, bytes.cpu_ms, read.wall_ms, read.cpu_ms,
        read.wall_ms / bytes.wall_ms, read.cpu_ms / bytes.cpu_ms, valid, sink ? "" : " ");
  }
  std::printf("  peak resident size %.0f MiB\n", PeakRssMb());
  return 0;
}
