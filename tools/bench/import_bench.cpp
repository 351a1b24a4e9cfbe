// Loading a large ISO-MME test: 100 channels of 100k samples each (10 s at 10 kHz), written by
// crashreel's own writer into a scratch folder, then read by ReadIsoMme. The baseline, measured
// in the same run, is reading the same files' bytes into memory and nothing else (the cost of
// the I/O from the page cache), and strtod over the same values (what a plain parser costs).
// Prints the median of several runs of each: `build/crashreel-import-bench [DIR [--keep]]`.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/iso_mme.hpp"
#include "tools/crashreel/heap.hpp"

namespace {

namespace fs = std::filesystem;
using namespace crashreel;

struct Times {
  double wall_ms, cpu_ms;  // medians; CPU time of the process (all threads)
};

template <typename F>
Times Median(int runs, F&& f) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < runs; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    f();
    cpu.push_back(1e3 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
    wall.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

std::string Slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::string s(static_cast<std::size_t>(fs::file_size(p)), '\0');
  f.read(s.data(), static_cast<std::streamsize>(s.size()));
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  crashreel::ConfigureHeap();  // as crashreel's main, so that the reads compare
  const fs::path dir =
      argc > 1 ? fs::path(argv[1]) : fs::temp_directory_path() / "crashreel-import-bench";
  constexpr int kChannels = 100;
  constexpr std::size_t kSamples = 100000;
  constexpr int kRuns = 5;
  fs::create_directories(dir);
  Run run;
  run.title = "bench";
  const auto time = TimeBase::Uniform(-0.01, 1e-4, kSamples);
  const char* dims[] = {"ACX", "ACY", "ACZ", "FOZ"};
  for (int i = 0; i < kChannels; ++i) {
    Channel c;
    char code[17];
    // Seat channels (no occupant to choose) at positions 1..4: distinct 16-character codes.
    std::snprintf(code, sizeof code, "1%cSEAT00%02d00%s0",
                  "123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ"[i / 25], i % 25, dims[i % 4]);
    c.name = c.code = code;
    c.quantity = i % 4 == 3 ? Quantity::kForce : Quantity::kAcceleration;
    c.time = time;
    c.values.resize(kSamples);
    for (std::size_t k = 0; k < kSamples; ++k)
      c.values[k] = 100 * std::sin(0.001 * static_cast<double>(k) * (1 + i)) + 1e-3 * i;
    run.channels.push_back(std::move(c));
  }
  // As lab systems write (7 significant digits, "4.148291E+01"), then at full precision (the
  // writer's default, shortest round-trip text).
  std::size_t sink = 0, channels = 0;
  double checksum = 0;
  for (const int digits : {7, 0}) {
    const auto written = std::chrono::steady_clock::now();
    IsoMmeHeader h;
    h.title = "bench";
    h.digits = digits;
    const fs::path mme = WriteIsoMme(run, dir / "bench", h);
    const double write_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - written).count();
    std::uintmax_t bytes = 0;
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(dir / "bench"))
      if (e.is_regular_file()) {
        bytes += e.file_size();
        files.push_back(e.path());
      }
    std::printf(
        "\nISO-MME test, %s: %d channels x %zu samples, %zu files, %.1f MB (written in %.2f s)\n",
        digits ? "7 significant digits" : "full precision", kChannels, kSamples, files.size(),
        static_cast<double>(bytes) / 1e6, write_s);

    const Times raw = Median(kRuns, [&] {
      for (const fs::path& p : files) sink += Slurp(p).size();
    });
    const Times strtod_t = Median(kRuns, [&] {
      for (const fs::path& p : files) {
        const std::string s = Slurp(p);
        const char* c = s.c_str();
        // Skip to the values (after the header's last line), then strtod each.
        const char* v = std::strstr(c, "Data status");
        if (!v) continue;
        v = std::strchr(v, '\n');
        char* end = nullptr;
        for (double x = std::strtod(v, &end); end != v; x = std::strtod(v, &end)) {
          checksum += x;
          v = end;
        }
      }
    });
    const Times read = Median(kRuns, [&] {
      const Run r = ReadIsoMme(mme);
      channels += r.channels.size();
    });
    const Run r = ReadIsoMme(mme);
    double max_error = 0;
    for (std::size_t i = 0; i < r.channels.size(); ++i)
      for (std::size_t k = 0; k < kSamples; k += 997)
        max_error =
            std::max(max_error, std::abs(r.channels[i].values[k] - run.channels[i].values[k]) /
                                    (1 + std::abs(run.channels[i].values[k])));
    std::printf("median of %d runs, ms (wall / CPU of all threads):\n", kRuns);
    std::printf("  read the files' bytes (baseline)   %8.1f / %8.1f\n", raw.wall_ms, raw.cpu_ms);
    std::printf("  bytes + strtod, one thread         %8.1f / %8.1f\n", strtod_t.wall_ms,
                strtod_t.cpu_ms);
    std::printf(
        "  ReadIsoMme (whole Run, SI)         %8.1f / %8.1f   wall %.1fx the byte read, "
        "%.2fx strtod\n",
        read.wall_ms, read.cpu_ms, read.wall_ms / raw.wall_ms, read.wall_ms / strtod_t.wall_ms);
    std::printf("  %zu channels read back; max relative difference from written %.1e\n",
                r.channels.size(), max_error);
    if (!(argc > 2 && std::string(argv[2]) == "--keep")) fs::remove_all(dir / "bench");
  }
  return sink == 0 || channels == 0 || !(checksum == checksum) ? 1 : 0;
}
