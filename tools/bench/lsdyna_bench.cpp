// Reading a 100 MB binout and rendering its first still: a binout of a deforming plate's nodes
// (an LS-DYNA nodout branch: 2000 nodes, R4 coordinates, one symbol table per state) written
// with crashreel's LSDA writer, then
//   - reading its bytes into memory (the baseline),
//   - ReadRunFile on it in this process (LSDA tables, every state's coordinates, the Run),
//   - `crashreel still scene.yaml --time 0` as a fresh process, start to exit (the user's
//     figure: read the binout, load the scene, render and write the first still),
//   - the same with deck.yaml: the binout moving a keyword deck's plate of quad shells.
// Medians of several runs. It prints figures and asserts nothing.
//   build/crashreel-lsdyna-bench [--dir DIR] [--runs N] [--mb M] [--keep]
//   build/crashreel-lsdyna-bench --seeds DIR     writes the fuzz seeds (tests/fuzz/seeds/)
//   build/crashreel-lsdyna-bench --example DIR   writes the README's example binout, deck and
//                                                scenes (scene.yaml: nodes; deck.yaml: parts)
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
#include "io/lsdyna_deck.hpp"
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

// A box of nx x ny x nz hexahedra (part `part`, nodes and elements numbered from `first`)
// centred on `c`, of size `size` (mm).
void AddBlock(KeywordDeck* d, std::int64_t part, std::int64_t first, const Eigen::Vector3d& c,
              const Eigen::Vector3d& size, int nx, int ny, int nz) {
  auto id = [&](int i, int j, int k) { return first + i + (nx + 1) * (j + (ny + 1) * k); };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        d->nodes.push_back({id(i, j, k), c + Eigen::Vector3d(size.x() * (i / double(nx) - 0.5),
                                                             size.y() * (j / double(ny) - 0.5),
                                                             size.z() * (k / double(nz) - 0.5))});
  std::int64_t e = first;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        d->solids.push_back(
            {e++,
             part,
             {id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1),
              id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)},
             0,
             0});
}

// The plate's keyword deck: its nodes at t = 0 joined by quad shells (part 10, deformable),
// and a rigid block for each rigid body about its first position (parts 1 and 2, titled as
// the rigid bodies' legends, *MAT_RIGID).
KeywordDeck PlateDeck(const LsDynaHistory& h, int nx, int ny) {
  KeywordDeck d;
  d.title = h.title;
  for (const LsDynaNode& n : h.nodes) d.nodes.push_back({n.id, n.position.front()});
  d.parts.push_back({10, "plate", 10, 10, false, "", 0});
  std::int64_t e = 1;
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const std::int64_t a = 100001 + j * nx + i;
      d.shells.push_back({e++, 10, {a, a + 1, a + nx + 1, a + nx, 0, 0, 0, 0}, 0, 0});
    }
  for (const LsDynaRigidBody& b : h.bodies) {
    d.parts.push_back({b.id, b.legend, b.id, b.id, true, "", 0});
    if (b.id == 1)
      AddBlock(&d, 1, 1000, b.position.front(), {40, 30, 16}, 2, 2, 1);
    else
      AddBlock(&d, b.id, 2000, b.position.front(), {40, 40, 16}, 3, 3, 2);
  }
  for (std::size_t k = 0; k < d.nodes.size(); ++k) d.node_index[d.nodes[k].id] = k;
  return d;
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
  fs::create_directories(root / "keyword_deck");
  const KeywordDeck deck = PlateDeck(small, 3, 2);
  Write(root / "keyword_deck" / "plate_fixed.k", FormatKeywordDeck(deck));
  Write(root / "keyword_deck" / "plate_free.k", FormatKeywordDeck(deck, true));
  KeywordDeck merged = deck;  // the impactor merged into the corner block's rigid body
  merged.merged.push_back({1, 2, 0, 0});
  Write(root / "keyword_deck" / "merged_free.k", FormatKeywordDeck(merged, true));
  std::printf("seeds written under %s\n", root.c_str());
}

void WriteDeckScene(const fs::path& dir) {
  std::ofstream(dir / "deck.yaml")
      << "# The plate's keyword deck: the plate drawn from its moving nodes, the two blocks\n"
         "# moved by their rigid bodies (binout0000's nodout and rbdout, mm-ms-kg).\n"
         "model: { file: model.k, units: mm-ms-kg }\n"
         "poses: binout0000\n"
         "units: mm\n"
         "camera: { preset: iso }\n"
         "output: { size: [1280, 720] }\n";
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
      const LsDynaHistory plate = Plate(21, 13, 41, 10.0, true);
      Write(out / "binout0000", FormatBinout(plate)[0]);
      WriteScene(out, true);
      Write(out / "model.k", FormatKeywordDeck(PlateDeck(plate, 21, 13)));
      WriteDeckScene(out);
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
  Write(work / "model.k", FormatKeywordDeck(PlateDeck(h, nx, ny)));
  WriteDeckScene(work);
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
  // The same binout moving its keyword deck's plate (1911 quad shells on the 2000 nodes).
  const std::string deck_still = (self.parent_path() / "crashreel").string() + " still " +
                                 (work / "deck.yaml").string() + " --time 0 -o " +
                                 (work / "deck.png").string() + " > /dev/null";
  const Timing deck = Median(runs, [&] { failures += std::system(deck_still.c_str()) != 0; });
  std::printf("  read the bytes           %7.0f ms (cpu %5.0f)\n", raw.wall_ms, raw.cpu_ms);
  std::printf(
      "  ReadRunFile (in process) %7.0f ms (cpu %5.0f): %zu node samples, %.1fx the bytes\n",
      read.wall_ms, read.cpu_ms, points, read.wall_ms / std::max(raw.wall_ms, 1e-3));
  std::printf(
      "  crashreel still --time 0 %7.0f ms wall (fresh process: read, scene, render, PNG)%s\n",
      first.wall_ms, failures ? "  [FAILED RUNS]" : "");
  std::printf(
      "  crashreel still deck.yaml %6.0f ms wall (the same binout moving its deck's shells)\n",
      deck.wall_ms);
  std::printf("  medians of %d runs\n", runs);
  std::printf(
      "bench: lsdyna_binout_mb=%.1f\nbench: lsdyna_read_bytes_ms=%.0f\n"
      "bench: lsdyna_read_run_ms=%.0f\nbench: lsdyna_first_still_ms=%.0f\n"
      "bench: lsdyna_deck_still_ms=%.0f\n",
      static_cast<double>(bytes.size()) / 1e6, raw.wall_ms, read.wall_ms, first.wall_ms,
      deck.wall_ms);
  if (keep)
    std::printf("kept %s\n", work.c_str());
  else
    fs::remove_all(work);
  if (sink == 12345) std::printf(" ");  // keeps the reads' result alive
  return failures == 0 ? 0 : 1;
}
