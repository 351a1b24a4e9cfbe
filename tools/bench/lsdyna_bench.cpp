// Reading a 100 MB binout and rendering its first still: a binout of a deforming plate's nodes
// (an LS-DYNA nodout branch: 2000 nodes, R4 coordinates, one symbol table per state) written
// with crashreel's LSDA writer, then
//   - reading its bytes into memory (the baseline),
//   - ReadRunFile on it in this process (LSDA tables, every state's coordinates, the Run),
//   - `crashreel still scene.yaml --time 0` as a fresh process, start to exit (the user's
//     figure: read the binout, load the scene, render and write the first still).
// Medians of several runs. It prints figures and asserts nothing.
//   build/crashreel-lsdyna-bench [--dir DIR] [--runs N] [--mb M] [--keep]
//   build/crashreel-lsdyna-bench --seeds DIR     writes the fuzz seeds (tests/fuzz/seeds/)
//   build/crashreel-lsdyna-bench --example DIR   writes the README's example binout + scene
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/binout.hpp"
#include "io/lsdyna_ascii.hpp"
#include "io/run_file.hpp"
#include "sim/kinematics/units.hpp"
#include "tools/bench/timing.hpp"
#include "tools/crashreel/heap.hpp"

namespace {

using namespace crashreel;
namespace fs = std::filesystem;

using bench::Median;
using bench::Timing;

void Write(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// A plate of nx by ny nodes (mm), 10 mm apart, struck from below in its middle: a bulge
// growing to 60 mm along -z (up in crashreel's SAE frame) over 10 ms while the whole plate
// moves 20 mm/ms in x; `states` states over `end_ms`. Two rigid
// bodies ride on it when `bodies` (a block at a corner turning about z, one at the dent).
LsDynaHistory Plate(int nx, int ny, std::size_t states, double end_ms, bool bodies) {
  LsDynaHistory h;
  h.title = "crashreel plate example";
  h.version = "crashreel lsda writer";
  h.date = "12/17/2026";
  for (std::size_t k = 0; k < states; ++k)
    h.node_times.push_back(end_ms * static_cast<double>(k) / static_cast<double>(states - 1));
  const double cx = 5.0 * (nx - 1), cy = 5.0 * (ny - 1);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      LsDynaNode n;
      n.id = 100001 + j * nx + i;
      if (i == nx / 2 && j == ny / 2) n.legend = "impact point";
      const double x = 10.0 * i, y = 10.0 * j;
      const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (0.09 * cx * cx);
      n.position.reserve(states);
      for (double t : h.node_times) {
        const double s = std::min(1.0, t / end_ms);
        n.position.emplace_back(x + 20.0 * t, y, -60.0 * s * s * std::exp(-r2));
      }
      h.nodes.push_back(std::move(n));
    }
  if (bodies) {
    h.body_times = h.node_times;
    for (int b = 0; b < 2; ++b) {
      LsDynaRigidBody r;
      r.id = 1 + b;
      r.legend = b == 0 ? "CORNER_BLOCK" : "IMPACTOR";
      for (double t : h.body_times) {
        const double s = std::min(1.0, t / end_ms);
        const double angle = b == 0 ? 0.8 * s : 0.0;
        const Eigen::Matrix3d rot =
            Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        r.position.emplace_back(b == 0 ? 20.0 * t : cx + 20.0 * t, b == 0 ? 0.0 : cy,
                                b == 0 ? -20.0 : -60.0 * s * s - 25.0);
        r.rows.push_back(rot.transpose());
      }
      h.bodies.push_back(r);
    }
  }
  return h;
}

void WriteSeeds(const fs::path& root) {
  const LsDynaHistory small = Plate(3, 2, 3, 1.0, true);
  fs::create_directories(root / "nodout");
  fs::create_directories(root / "rbdout");
  fs::create_directories(root / "binout");
  Write(root / "nodout" / "plate.nodout", FormatNodout(small));
  Write(root / "nodout" / "wide_fields.nodout", FormatNodout(small, 9));
  Write(root / "rbdout" / "plate.rbdout", FormatRbdout(small));
  LsDynaHistory nodal = small;
  nodal.bodies[1].nodal = true;
  Write(root / "rbdout" / "nodal_wide.rbdout", FormatRbdout(nodal, 9));
  Write(root / "binout" / "little_r4.binout", FormatBinout(small)[0]);
  BinoutLayout big;
  big.little_endian = false;
  big.length_size = 4;
  big.offset_size = 4;
  big.double_coordinates = true;
  Write(root / "binout" / "big_endian_4byte_r8.binout", FormatBinout(small, big)[0]);
  BinoutLayout split;
  split.pieces = 2;
  Write(root / "binout" / "mpp_piece1.binout", FormatBinout(small, split)[1]);
  std::printf("seeds written under %s\n", root.c_str());
}

void WriteScene(const fs::path& dir, bool readme) {
  std::ofstream(dir / "scene.yaml")
      << "# An LS-DYNA binout's nodes (a plate, mm-ms-kg) drawn as points.\n"
         "poses: { file: binout0000, units: mm-ms-kg }\n"
         "units: mm\n"
         "points: { size: "
      << (readme ? 6 : 3)
      << ", color: \"#d9501a\" }\n"
         "camera: { preset: iso }\n"
         "output: { size: [1280, 720] }\n";
}

}  // namespace

int main(int argc, char** argv) {
  ConfigureHeap();  // as crashreel's main does
  fs::path dir = "/tmp";
  int runs = 5;
  double mb = 100;
  bool keep = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "--seeds" && more) {
      WriteSeeds(argv[++i]);
      return 0;
    } else if (a == "--example" && more) {
      const fs::path out = argv[++i];
      fs::create_directories(out);
      Write(out / "binout0000", FormatBinout(Plate(21, 13, 41, 10.0, true))[0]);
      WriteScene(out, true);
      std::printf("example binout and scene written to %s\n", out.c_str());
      return 0;
    } else if (a == "--dir" && more) {
      dir = argv[++i];
    } else if (a == "--runs" && more) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--mb" && more) {
      mb = std::atof(argv[++i]);
    } else if (a == "--keep") {
      keep = true;
    } else {
      std::fprintf(stderr,
                   "usage: crashreel-lsdyna-bench [--dir DIR] [--runs N] [--mb M] [--keep] | "
                   "--seeds DIR | --example DIR\n");
      return 2;
    }
  }
  // 2000 nodes: 24 kB of coordinates per state, plus its records and symbol table.
  const int nx = 50, ny = 40;
  const double per_state = nx * ny * 12.0 + 400.0;
  const auto states = static_cast<std::size_t>(mb * 1e6 / per_state);
  const fs::path work = dir / ("crashreel-lsdyna-bench-" + std::to_string(::getpid()));
  fs::create_directories(work);
  const LsDynaHistory h = Plate(nx, ny, states, 10.0 * static_cast<double>(states) / 100.0, false);
  const std::string bytes = FormatBinout(h)[0];
  Write(work / "binout0000", bytes);
  WriteScene(work, false);
  std::printf("lsdyna bench: binout of %d nodes x %zu states, %.1f MB (%zu bytes)\n", nx * ny,
              states, static_cast<double>(bytes.size()) / 1e6, bytes.size());

  std::size_t sink = 0;
  const Timing raw = Median(runs, [&] {
    std::ifstream in(work / "binout0000", std::ios::binary);
    std::string b(bytes.size(), '\0');
    in.read(b.data(), static_cast<std::streamsize>(b.size()));
    sink += static_cast<unsigned char>(b[b.size() / 2]);
  });
  RunFileOptions options;
  options.units = ParseLsDynaUnits("mm-ms-kg");
  std::size_t points = 0;
  const Timing read = Median(runs, [&] {
    const Run run = ReadRunFile(work / "binout0000", options);
    points = run.points.size() * run.points[0].positions.size();
  });
  // The crashreel program beside this one.
  const fs::path self = fs::canonical("/proc/self/exe");
  const std::string still = (self.parent_path() / "crashreel").string() + " still " +
                            (work / "scene.yaml").string() + " --time 0 -o " +
                            (work / "first.png").string() + " > /dev/null";
  int failures = 0;
  const Timing first = Median(runs, [&] { failures += std::system(still.c_str()) != 0; });
  std::printf("  read the bytes           %7.0f ms (cpu %5.0f)\n", raw.wall_ms, raw.cpu_ms);
  std::printf(
      "  ReadRunFile (in process) %7.0f ms (cpu %5.0f): %zu node samples, %.1fx the bytes\n",
      read.wall_ms, read.cpu_ms, points, read.wall_ms / std::max(raw.wall_ms, 1e-3));
  std::printf(
      "  crashreel still --time 0 %7.0f ms wall (fresh process: read, scene, render, PNG)%s\n",
      first.wall_ms, failures ? "  [FAILED RUNS]" : "");
  std::printf("  medians of %d runs\n", runs);
  std::printf(
      "bench: lsdyna_binout_mb=%.1f\nbench: lsdyna_read_bytes_ms=%.0f\n"
      "bench: lsdyna_read_run_ms=%.0f\nbench: lsdyna_first_still_ms=%.0f\n",
      static_cast<double>(bytes.size()) / 1e6, raw.wall_ms, read.wall_ms, first.wall_ms);
  if (keep)
    std::printf("kept %s\n", work.c_str());
  else
    fs::remove_all(work);
  if (sink == 12345) std::printf(" ");  // keeps the reads' result alive
  return failures == 0 ? 0 : 1;
}
