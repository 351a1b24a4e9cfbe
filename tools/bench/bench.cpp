// crashreel-bench: the peers' Job A (../shared/bench/job-a.py) measured as that script measures
// it, plus where the time goes, the still latency, the 1080p rate and memory. It prints figures
// and asserts nothing (there are no timed unit tests anywhere).
//
// usage: crashreel-bench [--quick] [--runs N] [--no-aa] [--no-vtk] [--peers DIR] [--keep]
//   --runs N     alternating rounds (crashreel, then VTK); medians are reported (default 3)
//   --quick      one round, no 1080p and memory runs, 3 stills (about a minute)
//   --no-aa      passes --no-aa to crashreel (the breakdown still shows both)
//   --no-vtk     do not run the VTK peer even if it is there
//   --peers DIR  folder of job-a.py's peer scripts (default: shared/bench in the first ancestor
//                folder of this executable that has one)
//   --keep       keep the temporary folder (scene, movies) and print its path
// Typical use, from a Release build: build/crashreel-bench | tee bench.txt
//
// What it does:
//   1. Writes Job A into a temporary folder exactly as job-a.py does (the meshes of
//      gen_meshes.py: 12 segments of ~100k triangles in all plus a seat, as OBJ; the poses of
//      motion.py, 300 frames; 1280x720, shaded, x264 medium crf 23, no time stamp).
//   2. Rounds of fresh processes, wall clock around each: `crashreel render scene.yaml -o
//      cr.mp4`, then (when python3 with VTK 9, Xvfb and vtk_job.py are there) the plain-VTK
//      peer `vtk_job.py movie --mode pipe` on an Xvfb display; then crashreel at 1920x1080.
//      Frame counts are checked in the MP4's own sample table.
//   3. Encode-only as job-a.py: crashreel's movie decoded to raw RGB by ffmpeg, then encoded
//      three times by ffmpeg with x264 medium crf 23 (needs the ffmpeg program).
//   4. The breakdown, in child processes of this program on Job A's frames: CPU per frame of
//      clear + copy-out, geometry (vertex fetch, transform, clip, cull), raster, lighting, edge
//      smoothing (by difference of DrawStages), the time-stamp overlay, RGBA->YUV conversion
//      and x264 (FrameSink::times()), and the CPU of llvmpipe's threads against the caller's.
//   5. Still latency: `crashreel demo` once, then `crashreel still` of its scene at 1920x1080
//      from process start to exit, 10 times (median).
//   6. Memory: Job A at slowdown 10 (3000 frames) against the 300-frame runs' peak RSS.
//   "others" is how many cores other processes kept busy meanwhile (/proc/stat minus ours): the
//   machine is shared, and a figure taken next to someone's compiler is not comparable.
//
// Output: tables on stdout, job-a.py's own summary line, then one machine-readable line per
// figure ("bench: name=value"). Progress on stderr. Exit code 0 when every run succeeded.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "io/video.hpp"
#include "pipeline/render_setup.hpp"
#include "pipeline/scene_setup.hpp"
#include "render/overlay.hpp"
#include "render/renderer.hpp"
#include "render/scene.hpp"
#include "sim/kinematics/error.hpp"
#include "tools/crashreel/heap.hpp"

namespace crashreel::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Options {
  bool quick = false;
  bool keep = false;
  bool no_aa = false;
  bool no_vtk = false;
  int runs = 3;
  std::string peers;
  std::string child;        // internal: "stages" or "encode" in a child process
  std::string child_scene;  // internal: its scene file
};

constexpr const char* kUsage =
    "usage: crashreel-bench [--quick] [--runs N] [--no-aa] [--no-vtk] [--peers DIR] [--keep]\n";

[[noreturn]] void Usage(const std::string& message) {
  std::fprintf(stderr, "crashreel-bench: %s\n%s", message.c_str(), kUsage);
  std::exit(1);
}

Options ParseOptions(int argc, char** argv) {
  Options o;
  std::optional<int> runs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      o.quick = true;
    } else if (a == "--keep") {
      o.keep = true;
    } else if (a == "--no-aa") {
      o.no_aa = true;
    } else if (a == "--no-vtk") {
      o.no_vtk = true;
    } else if (a == "--peers" && i + 1 < argc) {
      o.peers = argv[++i];
    } else if (a == "--runs" && i + 1 < argc) {
      char* end = nullptr;
      const long v = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || v < 1 || v > 100) Usage("--runs needs a whole number from 1 to 100");
      runs = static_cast<int>(v);
    } else if (a == "--child" && i + 2 < argc) {
      o.child = argv[++i];
      o.child_scene = argv[++i];
      if (o.child != "stages" && o.child != "encode") Usage("bad --child");
    } else if (a == "--help" || a == "-h") {
      std::printf("%s", kUsage);
      std::exit(0);
    } else {
      Usage("unknown option '" + a + "'");
    }
  }
  if (o.quick) o.runs = 1;
  if (runs) o.runs = *runs;
  return o;
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string Format(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double Seconds(const timeval& tv) {
  return static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec);
}

// Busy CPU seconds of the whole machine so far (every process, /proc/stat): what other tenants
// used during a measurement is this delta minus our own CPU time.
double MachineBusySeconds() {
  std::ifstream in("/proc/stat");
  std::string cpu;
  in >> cpu;
  double ticks[8] = {};
  for (double& t : ticks) in >> t;
  const double idle = ticks[3] + ticks[4];  // idle, iowait
  double total = 0;
  for (double t : ticks) total += t;
  return (total - idle) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// CPU seconds per thread name of this process (/proc/self/task/*/stat: comm, utime, stime), so
// a figure can say how much went to llvmpipe's rasteriser threads and how much to the caller.
std::vector<std::pair<std::string, double>> ThreadCpuSeconds() {
  std::vector<std::pair<std::string, double>> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/proc/self/task", ec)) {
    std::ifstream in(entry.path() / "stat");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto open = text.find('('), close = text.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    std::string name = text.substr(open + 1, close - open - 1);
    std::istringstream rest(text.substr(close + 2));
    std::string field;
    double utime = 0, stime = 0;
    for (int k = 3; k <= 15 && rest >> field; ++k) {
      if (k == 14) utime = std::strtod(field.c_str(), nullptr);
      if (k == 15) stime = std::strtod(field.c_str(), nullptr);
    }
    // Threads of one role share a name prefix ("llvmpipe-0", "llvmpipe-1"): sum by role.
    if (name.rfind("llvmpipe", 0) == 0) name = "llvmpipe";
    const double seconds = (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& p) { return p.first == name; });
    if (it == out.end())
      out.emplace_back(name, seconds);
    else
      it->second += seconds;
  }
  return out;
}

// ---- machine facts ----------------------------------------------------------------------------

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) {
        std::string s = line.substr(colon + 1);
        s.erase(0, s.find_first_not_of(" \t"));
        return s;
      }
    }
  return "unknown";
}

std::string EnvOr(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}

// ---- Job A, as ../shared/bench/gen_meshes.py, motion.py and job-a.py write it --------------
// Same arithmetic in the same order as the Python, same printf formats: the same files.

using Vec3 = std::array<double, 3>;
struct ObjMesh {
  std::vector<Vec3> v, n;
  std::vector<std::array<int, 3>> f;
};

constexpr double kPi = 3.14159265358979323846;  // Python's math.pi

ObjMesh Ellipsoid(double rx, double ry, double rz, int nlat = 64, int nlon = 64) {
  ObjMesh m;
  m.v.push_back({0.0, 0.0, rz});
  m.n.push_back({0.0, 0.0, 1.0});
  for (int i = 1; i < nlat; ++i) {
    const double th = kPi * i / nlat;
    for (int j = 0; j < nlon; ++j) {
      const double ph = 2.0 * kPi * j / nlon;
      const double x = std::sin(th) * std::cos(ph), y = std::sin(th) * std::sin(ph),
                   z = std::cos(th);
      m.v.push_back({rx * x, ry * y, rz * z});
      const double nx = x / rx, ny = y / ry, nz = z / rz;
      const double l = std::sqrt(nx * nx + ny * ny + nz * nz);
      m.n.push_back({nx / l, ny / l, nz / l});
    }
  }
  m.v.push_back({0.0, 0.0, -rz});
  m.n.push_back({0.0, 0.0, -1.0});
  const int south = static_cast<int>(m.v.size()) - 1;
  const auto ring = [&](int i, int j) { return 1 + (i - 1) * nlon + (j % nlon); };
  for (int j = 0; j < nlon; ++j) m.f.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i < nlat - 1; ++i)
    for (int j = 0; j < nlon; ++j) {
      const int a = ring(i, j), b = ring(i + 1, j), c = ring(i + 1, j + 1), d = ring(i, j + 1);
      m.f.push_back({a, b, c});
      m.f.push_back({a, c, d});
    }
  for (int j = 0; j < nlon; ++j) m.f.push_back({ring(nlat - 1, j), south, ring(nlat - 1, j + 1)});
  return m;
}

ObjMesh Cylinder(double r, double h, int nseg = 128, int nh = 30) {
  ObjMesh m;
  for (int k = 0; k <= nh; ++k) {
    const double z = -h / 2 + h * k / nh;
    for (int j = 0; j < nseg; ++j) {
      const double ph = 2 * kPi * j / nseg;
      m.v.push_back({r * std::cos(ph), r * std::sin(ph), z});
      m.n.push_back({std::cos(ph), std::sin(ph), 0.0});
    }
  }
  const auto idx = [&](int k, int j) { return k * nseg + (j % nseg); };
  for (int k = 0; k < nh; ++k)
    for (int j = 0; j < nseg; ++j) {
      const int a = idx(k, j), b = idx(k, j + 1), c = idx(k + 1, j + 1), d = idx(k + 1, j);
      m.f.push_back({a, b, c});
      m.f.push_back({a, c, d});
    }
  for (const auto& [zc, s] : {std::pair{-h / 2, -1.0}, std::pair{h / 2, 1.0}}) {
    const int c0 = static_cast<int>(m.v.size());
    m.v.push_back({0.0, 0.0, zc});
    m.n.push_back({0.0, 0.0, s});
    for (int j = 0; j < nseg; ++j) {
      const double ph = 2 * kPi * j / nseg;
      m.v.push_back({r * std::cos(ph), r * std::sin(ph), zc});
      m.n.push_back({0.0, 0.0, s});
    }
    for (int j = 0; j < nseg; ++j) {
      const int a = c0 + 1 + j, b = c0 + 1 + (j + 1) % nseg;
      m.f.push_back(s < 0 ? std::array<int, 3>{c0, b, a} : std::array<int, 3>{c0, a, b});
    }
  }
  return m;
}

ObjMesh Box(double sx, double sy, double sz, int ndiv = 26, Vec3 centre = {0.0, 0.0, 0.0}) {
  ObjMesh m;
  const double half[3] = {sx / 2, sy / 2, sz / 2};
  // (normal, u axis, v axis) with u x v = normal
  const int faces[6][3][3] = {
      {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}};
  for (const auto& face : faces) {
    const int base = static_cast<int>(m.v.size());
    const int* nrm = face[0];
    const int* ua = face[1];
    const int* va = face[2];
    for (int a = 0; a <= ndiv; ++a)
      for (int b = 0; b <= ndiv; ++b) {
        const double s = -1 + 2.0 * a / ndiv, t = -1 + 2.0 * b / ndiv;
        double p[3];
        for (int k = 0; k < 3; ++k)
          p[k] = nrm[k] * half[k] + ua[k] * s * half[k] + va[k] * t * half[k];
        m.v.push_back({p[0] + centre[0], p[1] + centre[1], p[2] + centre[2]});
        m.n.push_back({double(nrm[0]), double(nrm[1]), double(nrm[2])});
      }
    const auto g = [&](int a, int b) { return base + a * (ndiv + 1) + b; };
    for (int a = 0; a < ndiv; ++a)
      for (int b = 0; b < ndiv; ++b) {
        m.f.push_back({g(a, b), g(a + 1, b), g(a + 1, b + 1)});
        m.f.push_back({g(a, b), g(a + 1, b + 1), g(a, b + 1)});
      }
  }
  return m;
}

ObjMesh Merge(ObjMesh a, const ObjMesh& b) {
  const int o = static_cast<int>(a.v.size());
  a.v.insert(a.v.end(), b.v.begin(), b.v.end());
  a.n.insert(a.n.end(), b.n.begin(), b.n.end());
  for (const auto& f : b.f) a.f.push_back({f[0] + o, f[1] + o, f[2] + o});
  return a;
}

void WriteObj(const fs::path& path, const std::string& name, const ObjMesh& m) {
  std::string text;
  char line[160];
  std::snprintf(line, sizeof line, "# benchmark mesh %s: %zu vertices, %zu triangles\n",
                name.c_str(), m.v.size(), m.f.size());
  text += line;
  text += "o " + name + "\n";
  for (const auto& p : m.v) {
    std::snprintf(line, sizeof line, "v %.6f %.6f %.6f\n", p[0], p[1], p[2]);
    text += line;
  }
  for (const auto& p : m.n) {
    std::snprintf(line, sizeof line, "vn %.6f %.6f %.6f\n", p[0], p[1], p[2]);
    text += line;
  }
  for (const auto& f : m.f) {
    std::snprintf(line, sizeof line, "f %d//%d %d//%d %d//%d\n", f[0] + 1, f[0] + 1, f[1] + 1,
                  f[1] + 1, f[2] + 1, f[2] + 1);
    text += line;
  }
  std::ofstream(path) << text;
}

struct Segment {
  const char* name;
  char shape;  // e ellipsoid, c cylinder, b box
  Vec3 size, loc, rot, color;
};

const std::vector<Segment>& Segments() {
  constexpr double d90 = kPi / 2;
  static const std::vector<Segment> s = {
      {"head", 'e', {0.09, 0.075, 0.11}, {0.00, 0.00, 1.30}, {0, 0, 0}, {0.95, 0.75, 0.20}},
      {"neck", 'c', {0.045, 0.10, 0}, {-0.02, 0.00, 1.15}, {0, 0, 0}, {0.30, 0.30, 0.30}},
      {"thorax", 'b', {0.22, 0.34, 0.42}, {-0.05, 0.00, 0.88}, {0, 0, 0}, {0.95, 0.75, 0.20}},
      {"pelvis", 'e', {0.13, 0.17, 0.10}, {0.00, 0.00, 0.55}, {0, 0, 0}, {0.85, 0.65, 0.15}},
      {"upper_arm_l", 'c', {0.045, 0.30, 0}, {-0.04, 0.22, 0.90}, {0, 0, 0}, {0.20, 0.50, 0.90}},
      {"upper_arm_r", 'c', {0.045, 0.30, 0}, {-0.04, -0.22, 0.90}, {0, 0, 0}, {0.90, 0.30, 0.25}},
      {"forearm_l", 'c', {0.04, 0.28, 0}, {0.10, 0.22, 0.75}, {0, d90, 0}, {0.25, 0.60, 0.95}},
      {"forearm_r", 'c', {0.04, 0.28, 0}, {0.10, -0.22, 0.75}, {0, d90, 0}, {0.95, 0.40, 0.30}},
      {"thigh_l", 'c', {0.075, 0.42, 0}, {0.20, 0.10, 0.56}, {0, d90, 0}, {0.20, 0.70, 0.40}},
      {"thigh_r", 'c', {0.075, 0.42, 0}, {0.20, -0.10, 0.56}, {0, d90, 0}, {0.70, 0.30, 0.70}},
      {"shank_l", 'c', {0.055, 0.40, 0}, {0.42, 0.10, 0.33}, {0, 0, 0}, {0.25, 0.80, 0.50}},
      {"shank_r", 'c', {0.055, 0.40, 0}, {0.42, -0.10, 0.33}, {0, 0, 0}, {0.80, 0.40, 0.80}},
  };
  return s;
}

constexpr int kJobFrames = 300, kJobFps = 30;

// motion.pose(i, f): location and Euler XYZ (radians) of segment i at frame f.
void JobPose(int i, int f, Vec3* loc, Vec3* rot) {
  const Segment& s = Segments()[static_cast<std::size_t>(i)];
  const double t = static_cast<double>(f) / kJobFps, two_pi = 2.0 * kPi;
  *loc = {s.loc[0] + 0.04 * std::sin(two_pi * 0.5 * t + 0.4 * i),
          s.loc[1] + 0.03 * std::sin(two_pi * 0.7 * t + 0.9 * i),
          s.loc[2] + 0.02 * std::sin(two_pi * 0.9 * t + 1.3 * i)};
  *rot = {s.rot[0] + 0.25 * std::sin(two_pi * 0.3 * t + 0.5 * i),
          s.rot[1] + 0.35 * std::sin(two_pi * 0.4 * t + 0.8 * i),
          s.rot[2] + 0.20 * std::sin(two_pi * 0.6 * t + 1.1 * i)};
}

// Python's round() (half to even) of 255 x, as "#rrggbb".
std::string Hex(const Vec3& c) {
  char text[16];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", static_cast<int>(std::nearbyint(255 * c[0])),
                static_cast<int>(std::nearbyint(255 * c[1])),
                static_cast<int>(std::nearbyint(255 * c[2])));
  return text;
}

struct JobA {
  fs::path scene;
  std::size_t triangles = 0;
};

JobA WriteJobA(const fs::path& dir) {
  JobA job;
  fs::create_directories(dir / "meshes");
  for (const Segment& s : Segments()) {
    const ObjMesh m = s.shape == 'e'   ? Ellipsoid(s.size[0], s.size[1], s.size[2])
                      : s.shape == 'c' ? Cylinder(s.size[0], s.size[1])
                                       : Box(s.size[0], s.size[1], s.size[2]);
    WriteObj(dir / "meshes" / (std::string(s.name) + ".obj"), s.name, m);
    job.triangles += m.f.size();
  }
  const ObjMesh seat = Merge(Box(0.50, 0.50, 0.10, 13, {0.0, 0.0, 0.40}),
                             Box(0.08, 0.50, 0.70, 13, {-0.29, 0.0, 0.80}));
  WriteObj(dir / "meshes" / "seat.obj", "seat", seat);
  job.triangles += seat.f.size();

  // Poses: R = Rz Ry Rx (motion.rotation) written as Bryant angles (intrinsic x-y'-z'', what
  // scipy's as_euler("XYZ") gives job-a.py): R = Rx(a) Ry(b) Rz(c).
  std::string rows = "time_s,segment,x_m,y_m,z_m,phi1_deg,phi2_deg,phi3_deg\n";
  char row[256];
  for (int f = 0; f < kJobFrames; ++f)
    for (int i = 0; i < static_cast<int>(Segments().size()); ++i) {
      Vec3 loc, rot;
      JobPose(i, f, &loc, &rot);
      const double cx = std::cos(rot[0]), sx = std::sin(rot[0]), cy = std::cos(rot[1]),
                   sy = std::sin(rot[1]), cz = std::cos(rot[2]), sz = std::sin(rot[2]);
      const double r[3][3] = {{cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx},
                              {sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx},
                              {-sy, cy * sx, cy * cx}};
      const double deg = 180 / kPi;
      const double b = std::asin(std::clamp(r[0][2], -1.0, 1.0));
      const double a = std::atan2(-r[1][2], r[2][2]), c = std::atan2(-r[0][1], r[0][0]);
      std::snprintf(row, sizeof row, "%.6f,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                    static_cast<double>(f) / kJobFps, Segments()[static_cast<std::size_t>(i)].name,
                    loc[0], loc[1], loc[2], a * deg, b * deg, c * deg);
      rows += row;
    }
  std::ofstream(dir / "poses.csv") << rows;
  std::string occupant = "units: m\nsegments:\n";
  for (const Segment& s : Segments())
    occupant += "  " + std::string(s.name) + ": { geometry: meshes/" + s.name + ".obj, color: \"" +
                Hex(s.color) + "\" }\n";
  std::ofstream(dir / "occ.yaml") << occupant;
  // job-a.py's scene, its Python reprs of motion.py's numbers included.
  std::ofstream(dir / "scene.yaml")
      << "\nposes: poses.csv\noccupant: occ.yaml\nunits: m\nobjects:\n"
         "  - { name: seat, geometry: meshes/seat.obj, attach: ground, color: \""
      << Hex({0.45, 0.45, 0.48})
      << "\" }\n"
         "view: { mode: shaded, ref: sled, grid: false, background: \""
      << Hex({0.20, 0.22, 0.28})
      << "\" }\n"
         "camera: { eye: [1.75, -2.05, 1.4], target: [0.1, 0.0, 0.78], up: [0, 0, 1], "
         "projection: perspective, fov_deg: 30.0 }\n"
         "overlay: { time: false }\n"
         "output: { size: [1280, 720], fps: 30, slowdown: 1, crf: 23, preset: medium }\n";
  job.scene = dir / "scene.yaml";
  return job;
}

std::uint64_t BigEndian(const unsigned char* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = v << 8 | p[i];
  return v;
}

// Sums the sample counts of the stts box of the first video track; -1 if it cannot be found.
std::int64_t Mp4VideoSamples(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return -1;
  // Top level: find moov (read whole; it is small), skipping mdat without reading it.
  std::string moov;
  for (;;) {
    unsigned char header[16];
    if (!in.read(reinterpret_cast<char*>(header), 8)) return -1;
    std::uint64_t size = BigEndian(header, 4);
    std::uint64_t header_size = 8;
    if (size == 1) {
      if (!in.read(reinterpret_cast<char*>(header + 8), 8)) return -1;
      size = BigEndian(header + 8, 8);
      header_size = 16;
    }
    if (size != 0 && size < header_size) return -1;
    const std::string type(reinterpret_cast<char*>(header + 4), 4);
    if (type == "moov") {
      if (size == 0) return -1;
      moov.resize(size - header_size);
      if (!in.read(moov.data(), static_cast<std::streamsize>(moov.size()))) return -1;
      break;
    }
    if (size == 0) return -1;
    in.seekg(static_cast<std::streamoff>(size - header_size), std::ios::cur);
  }
  struct Box {
    std::string type;
    std::string_view body;
  };
  auto children = [](std::string_view data) {
    std::vector<Box> boxes;
    while (data.size() >= 8) {
      const auto* p = reinterpret_cast<const unsigned char*>(data.data());
      std::uint64_t size = BigEndian(p, 4), header = 8;
      if (size == 1 && data.size() >= 16) {
        size = BigEndian(p + 8, 8);
        header = 16;
      }
      if (size == 0) size = data.size();
      if (size < header || size > data.size()) break;
      boxes.push_back({std::string(data.substr(4, 4)), data.substr(header, size - header)});
      data.remove_prefix(size);
    }
    return boxes;
  };
  auto find = [&](std::string_view data, const char* type) -> std::optional<std::string_view> {
    for (const Box& b : children(data))
      if (b.type == type) return b.body;
    return std::nullopt;
  };
  for (const Box& trak : children(moov)) {
    if (trak.type != "trak") continue;
    const auto mdia = find(trak.body, "mdia");
    if (!mdia) continue;
    const auto hdlr = find(*mdia, "hdlr");  // version/flags(4), pre_defined(4), handler(4)
    if (!hdlr || hdlr->size() < 12 || hdlr->substr(8, 4) != "vide") continue;
    const auto minf = find(*mdia, "minf");
    const auto stbl = minf ? find(*minf, "stbl") : std::nullopt;
    const auto stts = stbl ? find(*stbl, "stts") : std::nullopt;
    if (!stts || stts->size() < 8) return -1;
    const auto* p = reinterpret_cast<const unsigned char*>(stts->data());
    const std::uint64_t entries = BigEndian(p + 4, 4);
    if (stts->size() < 8 + 8 * entries) return -1;
    std::int64_t samples = 0;
    for (std::uint64_t e = 0; e < entries; ++e)
      samples += static_cast<std::int64_t>(BigEndian(p + 8 + 8 * e, 4));
    return samples;
  }
  return -1;
}

// ---- child processes --------------------------------------------------------------------------

struct ChildResult {
  int status = -1;     // exit code, or 128 + signal
  std::string output;  // stdout and stderr, merged
  double wall_s = 0, user_s = 0, sys_s = 0;
  double max_rss_mb = 0;
  double machine_busy_s = 0;  // CPU seconds the whole machine spent meanwhile
  double cpu_s() const { return user_s + sys_s; }
  double others_cores() const { return std::max(0.0, machine_busy_s - cpu_s()) / wall_s; }
};

// fork/exec (PATH searched) of `args` in `cwd` with `env` added, stdout and stderr through one
// pipe; wait4 gives the child's own rusage (peak RSS of the exec'd image).
ChildResult RunChild(const std::vector<std::string>& args, const fs::path& cwd = {},
                     const std::vector<std::string>& env = {}) {
  std::vector<std::string> storage = args;
  std::vector<char*> argv;
  for (auto& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  int fds[2];
  if (pipe(fds) != 0) throw Error(std::string("pipe: ") + std::strerror(errno));
  std::fflush(nullptr);
  const double busy0 = MachineBusySeconds();
  const auto started = Clock::now();
  const pid_t pid = fork();
  if (pid < 0) throw Error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    dup2(fds[1], 1);
    dup2(fds[1], 2);
    close(fds[0]);
    close(fds[1]);
    if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(126);
    for (const std::string& e : env) putenv(const_cast<char*>(e.c_str()));
    execvp(argv[0], argv.data());
    std::fprintf(stderr, "exec %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  close(fds[1]);
  ChildResult r;
  char buffer[4096];
  for (;;) {
    const ssize_t n = read(fds[0], buffer, sizeof buffer);
    if (n > 0) {
      r.output.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  close(fds[0]);
  int status = 0;
  rusage usage{};
  while (wait4(pid, &status, 0, &usage) < 0)
    if (errno != EINTR) throw Error(std::string("wait4: ") + std::strerror(errno));
  r.wall_s = std::chrono::duration<double>(Clock::now() - started).count();
  r.machine_busy_s = MachineBusySeconds() - busy0;
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.user_s = Seconds(usage.ru_utime);
  r.sys_s = Seconds(usage.ru_stime);
  r.max_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // KiB on Linux
  return r;
}

bool Works(const std::vector<std::string>& args) { return RunChild(args).status == 0; }

// A movie run: wall time and frame count from the MP4's own sample table.
struct MovieRun {
  ChildResult child;
  std::int64_t frames = -1;
  double fps() const { return static_cast<double>(frames) / child.wall_s; }
};

MovieRun RenderMovie(const fs::path& crashreel, const fs::path& dir, const std::string& out,
                     std::vector<std::string> extra, std::int64_t expected, bool* ok) {
  std::error_code ec;
  fs::remove(dir / out, ec);
  std::vector<std::string> args = {crashreel.string(), "render", "scene.yaml", "-o", out};
  args.insert(args.end(), extra.begin(), extra.end());
  MovieRun r;
  r.child = RunChild(args, dir);
  r.frames = Mp4VideoSamples(dir / out);
  if (r.child.status != 0 || r.frames != expected) {
    std::printf("  PROBLEM: %s: exit %d, %lld frames (expected %lld): %s\n", out.c_str(),
                r.child.status, static_cast<long long>(r.frames), static_cast<long long>(expected),
                r.child.output.c_str());
    *ok = false;
  }
  return r;
}

// The first ancestor folder of `start` holding shared/bench/job-a.py.
fs::path FindPeers(fs::path start) {
  for (int k = 0; k < 6 && !start.empty(); ++k, start = start.parent_path()) {
    const fs::path p = start / "shared" / "bench";
    std::error_code ec;
    if (fs::exists(p / "job-a.py", ec) && fs::exists(p / "vtk_job.py", ec)) return p;
    if (start == start.parent_path()) break;
  }
  return {};
}

// ---- in-process children: the breakdown ------------------------------------------------------

// Frames of Job A spread over the run: every third of the 300.
std::vector<double> SampleTimes(const pipeline::Timeline& timeline) {
  std::vector<double> t;
  for (std::int64_t k = 0; k < timeline.FrameCount(); k += 3) t.push_back(timeline.TimeOf(k));
  return t;
}

struct StageCost {
  double cpu_ms = 0, caller_ms = 0, llvmpipe_ms = 0, fps = 0;
};

double ThreadsMs(const std::vector<std::pair<std::string, double>>& before,
                 const std::vector<std::pair<std::string, double>>& after, bool llvmpipe) {
  double sum = 0;
  for (const auto& [name, s] : after) {
    if ((name == "llvmpipe") != llvmpipe) continue;
    double s0 = 0;
    for (const auto& [name0, v] : before)
      if (name0 == name) s0 = v;
    sum += s - s0;
  }
  return 1e3 * sum;
}

// `crashreel-bench --child stages SCENE`: each DrawStages level over the sample frames, then the
// time-stamp overlay; prints "stage NAME cpu=.. caller=.. llvmpipe=.. fps=.." per level.
int StagesChild(const Options& opt) {
  const pipeline::LoadedScene scene = pipeline::LoadSceneFiles(opt.child_scene);
  const pipeline::RenderSetup setup = pipeline::PrepareRender(scene);
  const std::vector<double> times = SampleTimes(scene.timeline());
  const double n = static_cast<double>(times.size());
  struct Level {
    const char* name;
    render::DrawStages stages;
    bool aa;
  };
  const Level levels[] = {{"copy", render::DrawStages::kClearAndCopy, false},
                          {"geometry", render::DrawStages::kGeometry, false},
                          {"raster", render::DrawStages::kUnlit, false},
                          {"lit", render::DrawStages::kLit, false},
                          {"lit_lines_aa", render::DrawStages::kLit, true},
                          {"all_aa", render::DrawStages::kAll, true}};
  Image image;
  for (const Level& level : levels) {
    render::Renderer renderer({setup.output.width, setup.output.height, level.aa, level.stages});
    for (const Mesh& mesh : setup.meshes) renderer.AddMesh(mesh);
    renderer.Draw(setup.At(times[0]), &image);  // shaders compiled, buffers paged in
    const auto threads0 = ThreadCpuSeconds();
    const double cpu0 = CpuSeconds();
    const auto t0 = Clock::now();
    for (double t : times) renderer.Draw(setup.At(t), &image);
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const auto threads1 = ThreadCpuSeconds();
    std::printf("stage %s cpu=%.4f caller=%.4f llvmpipe=%.4f fps=%.3f\n", level.name,
                1e3 * (CpuSeconds() - cpu0) / n, ThreadsMs(threads0, threads1, false) / n,
                ThreadsMs(threads0, threads1, true) / n, n / wall);
  }
  // The time stamp as the demo draws it (Job A has none), on the last frame.
  render::TextOverlay overlay(setup.output.height, setup.style.background);
  const Image frame = image;
  double cpu = 0;
  for (double t : times) {
    image = frame;
    const double c0 = CpuSeconds();
    overlay.Draw({{render::FormatTime("t = %.1f ms", t, 1000.0), render::TextAnchor::kTopLeft}},
                 &image);
    cpu += CpuSeconds() - c0;
  }
  std::printf("overlay cpu=%.4f\n", 1e3 * cpu / n);
  return 0;
}

// `crashreel-bench --child encode SCENE`: OpenFrameSink fed 300 frames (a ring of 30 drawn ones,
// played back and forth, copied per frame as the CLI hands frames over); prints the sink's
// conversion and encoding CPU per frame and the rate.
int EncodeChild(const Options& opt) {
  const pipeline::LoadedScene scene = pipeline::LoadSceneFiles(opt.child_scene);
  const pipeline::RenderSetup setup = pipeline::PrepareRender(scene);
  const pipeline::Timeline timeline = scene.timeline();
  const std::int64_t n = timeline.FrameCount();
  std::vector<Image> ring;
  {
    pipeline::FrameRenderer renderer(setup);
    for (std::int64_t k = 0; k < 30; ++k) {
      ring.emplace_back();
      renderer.Draw(timeline.TimeOf(k), k, &ring.back());
    }
  }
  VideoSettings settings;
  settings.width = scene.spec.output.width;
  settings.height = scene.spec.output.height;
  settings.fps = scene.spec.output.fps;
  settings.crf = scene.spec.output.crf;
  settings.preset = scene.spec.output.preset;
  const fs::path out = fs::path(opt.child_scene).parent_path() / "encode-only.mp4";
  auto sink = OpenFrameSink(out, settings);
  const double cpu0 = CpuSeconds();
  const auto t0 = Clock::now();
  for (std::int64_t k = 0; k < n; ++k) {
    const std::int64_t i = k % 58 < 30 ? k % 58 : 58 - k % 58;
    sink->Write(ring[static_cast<std::size_t>(i)]);
  }
  sink->Finish();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const FrameSinkTimes times = sink->times();
  const double f = static_cast<double>(n);
  std::printf("encode cpu=%.4f convert=%.4f x264=%.4f fps=%.3f frames=%lld\n",
              1e3 * (CpuSeconds() - cpu0) / f, 1e3 * times.convert_s / f, 1e3 * times.encode_s / f,
              f / wall, static_cast<long long>(Mp4VideoSamples(out)));
  return 0;
}

std::map<std::string, double> ParseFields(const std::string& line) {
  std::map<std::string, double> m;
  std::istringstream in(line);
  std::string word;
  while (in >> word)
    if (const auto eq = word.find('='); eq != std::string::npos)
      m[word.substr(0, eq)] = std::strtod(word.c_str() + eq + 1, nullptr);
  return m;
}

// Lines of `output` starting with `prefix`, each parsed into fields.
std::vector<std::pair<std::string, std::map<std::string, double>>> Lines(
    const std::string& output, const std::string& prefix) {
  std::vector<std::pair<std::string, std::map<std::string, double>>> v;
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) {
      std::istringstream words(line);
      std::string first, name;
      words >> first >> name;
      v.emplace_back(name, ParseFields(line));
    }
  return v;
}

struct Figures {
  std::vector<std::pair<std::string, std::string>> lines;
  void Add(const std::string& key, double v, const char* format = "%.2f") {
    lines.emplace_back(key, Format(format, v));
  }
  void AddText(const std::string& key, const std::string& v) {
    lines.emplace_back(key, "\"" + v + "\"");
  }
};

// The temporary folder, removed on every way out unless --keep.
struct TempDir {
  fs::path path;
  bool keep = false;
  TempDir() {
    char pattern[] = "/tmp/crashreel-bench-XXXXXX";
    if (!mkdtemp(pattern)) throw Error(std::string("mkdtemp: ") + std::strerror(errno));
    path = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    if (!keep) fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

// ---- the run ----------------------------------------------------------------------------------

struct Xvfb {
  pid_t pid = -1;
  ~Xvfb() {
    if (pid > 0) {
      kill(pid, SIGTERM);
      waitpid(pid, nullptr, 0);
    }
  }
};

int Main(int argc, char** argv) {
  const Options opt = ParseOptions(argc, argv);
  // As crashreel's main: without it llvmpipe's per-frame buffers are handed back to the kernel
  // and faulted in again, and the children would not compare.
  ConfigureHeap();
  if (opt.child == "stages") return StagesChild(opt);
  if (opt.child == "encode") return EncodeChild(opt);

  const fs::path self = fs::read_symlink("/proc/self/exe");
  const fs::path crashreel = self.parent_path() / "crashreel";
  if (access(crashreel.c_str(), X_OK) != 0)
    throw Error(crashreel.string() + ": not found next to crashreel-bench (build both)");
  TempDir dir;
  dir.keep = opt.keep;
  const std::vector<std::string> extra =
      opt.no_aa ? std::vector<std::string>{"--no-aa"} : std::vector<std::string>{};

  const long nproc = sysconf(_SC_NPROCESSORS_ONLN);
  std::printf("crashreel-bench: Job A, %d round(s)%s\n", opt.runs, opt.no_aa ? ", --no-aa" : "");
  std::printf("machine   nproc %ld, %s, LP_NUM_THREADS=%s\n", nproc, CpuModel().c_str(),
              EnvOr("LP_NUM_THREADS", "(unset)").c_str());
  const JobA job = WriteJobA(dir.path);
  std::printf(
      "scene     %s: 12 segments + seat, %zu triangles, 300 frames, 1280x720, x264 "
      "medium crf 23\n",
      job.scene.c_str(), job.triangles);

  // The peers: VTK through vtk_job.py on an Xvfb display, ffmpeg for encode-only.
  const fs::path peers = !opt.peers.empty() ? fs::path(opt.peers) : FindPeers(self.parent_path());
  const bool have_ffmpeg = Works({"ffmpeg", "-version"});
  bool have_vtk = !opt.no_vtk && !peers.empty() &&
                  Works({"/usr/bin/python3", "-c", "import vtkmodules.vtkRenderingOpenGL2"}) &&
                  Works({"sh", "-c", "command -v Xvfb"});
  std::printf("peers     %s; VTK %s; ffmpeg %s\n",
              peers.empty() ? "(no job-a.py found)" : peers.c_str(),
              have_vtk ? "yes" : "no (VTK ratio skipped)",
              have_ffmpeg ? "yes" : "no (encode-only skipped)");
  Xvfb xvfb;
  if (have_vtk) {
    std::fflush(nullptr);
    xvfb.pid = fork();
    if (xvfb.pid == 0) {
      const int null = open("/dev/null", O_WRONLY);
      dup2(null, 1);
      dup2(null, 2);
      execlp("Xvfb", "Xvfb", ":78", "-screen", "0", "1920x1080x24", "-nolisten", "tcp", nullptr);
      _exit(127);
    }
    sleep(2);
  }
  const std::vector<std::string> vtk_env = {"DISPLAY=:78",
                                            "JOB_MESHES=" + (dir.path / "meshes").string()};
  fs::create_directories(dir.path / "vtk");

  bool ok = true;
  std::vector<MovieRun> cr, hd;
  std::vector<ChildResult> vtk;
  for (int round = 0; round < opt.runs; ++round) {
    std::fprintf(stderr, "crashreel-bench: round %d/%d: crashreel", round + 1, opt.runs);
    cr.push_back(RenderMovie(crashreel, dir.path, "cr.mp4", extra, kJobFrames, &ok));
    std::fprintf(stderr, " %.1f fps", cr.back().fps());
    if (have_vtk) {
      vtk.push_back(RunChild({"/usr/bin/python3", (peers / "vtk_job.py").string(), "movie",
                              "--mode", "pipe", "--out", (dir.path / "vtk").string()},
                             dir.path, vtk_env));
      if (vtk.back().status != 0) {
        std::printf("  VTK peer failed: %s\n", vtk.back().output.c_str());
        have_vtk = false;
        vtk.clear();
      } else {
        std::fprintf(stderr, ", VTK %.1f fps", kJobFrames / vtk.back().wall_s);
      }
    }
    if (!opt.quick) {
      std::vector<std::string> big = extra;
      big.insert(big.end(), {"--size", "1920x1080"});
      hd.push_back(RenderMovie(crashreel, dir.path, "cr1080.mp4", big, kJobFrames, &ok));
      std::fprintf(stderr, ", 1080p %.1f fps", hd.back().fps());
    }
    std::fprintf(stderr, "\n");
  }

  // Encode-only as job-a.py: the movie's frames as raw RGB, encoded three times by ffmpeg.
  std::vector<double> enc;
  if (have_ffmpeg) {
    const std::string raw = (dir.path / "frames.rgb").string();
    if (RunChild({"ffmpeg", "-v", "error", "-y", "-i", "cr.mp4", "-f", "rawvideo", "-pix_fmt",
                  "rgb24", raw},
                 dir.path)
            .status == 0) {
      for (int k = 0; k < 3; ++k)
        enc.push_back(RunChild({"ffmpeg",   "-v",    "error",    "-y",       "-f",      "rawvideo",
                                "-pix_fmt", "rgb24", "-s",       "1280x720", "-r",      "30",
                                "-i",       raw,     "-c:v",     "libx264",  "-preset", "medium",
                                "-crf",     "23",    "-pix_fmt", "yuv420p",  "enc.mp4"},
                               dir.path)
                          .wall_s);
    }
    std::error_code ec;
    fs::remove(raw, ec);
  }

  // The breakdown and the sink's figures, each in a fresh process.
  std::fprintf(stderr, "crashreel-bench: breakdown\n");
  const ChildResult stages = RunChild({self.string(), "--child", "stages", job.scene.string()});
  const ChildResult encode = RunChild({self.string(), "--child", "encode", job.scene.string()});
  if (stages.status != 0 || encode.status != 0) {
    std::printf("  PROBLEM: breakdown children failed:\n%s\n%s\n", stages.output.c_str(),
                encode.output.c_str());
    ok = false;
  }

  // Still latency of the demo scene at 1080p.
  std::fprintf(stderr, "crashreel-bench: demo and stills\n");
  const fs::path demo = dir.path / "demo";
  const ChildResult demo_run = RunChild({crashreel.string(), "demo", "-o", demo.string()});
  std::vector<double> still;
  if (demo_run.status != 0) {
    std::printf("  PROBLEM: crashreel demo failed: %s\n", demo_run.output.c_str());
    ok = false;
  } else {
    for (int k = 0; k < (opt.quick ? 3 : 10); ++k) {
      const ChildResult s =
          RunChild({crashreel.string(), "still", (demo / "run" / "scene.yaml").string(), "--time",
                    "0.118", "--size", "1920x1080", "-o", (dir.path / "still.png").string()});
      if (s.status != 0) {
        std::printf("  PROBLEM: still failed: %s\n", s.output.c_str());
        ok = false;
        break;
      }
      still.push_back(s.wall_s);
    }
  }

  // Memory: 3000 frames against 300.
  std::optional<MovieRun> long_run;
  if (!opt.quick) {
    std::fprintf(stderr, "crashreel-bench: memory run (3000 frames)\n");
    std::vector<std::string> slow = extra;
    slow.insert(slow.end(), {"--slowdown", "10"});
    long_run = RenderMovie(crashreel, dir.path, "long.mp4", slow, 10 * kJobFrames - 9, &ok);
  }

  // ---- report ----
  auto walls = [](const std::vector<MovieRun>& v) {
    std::vector<double> w;
    for (const auto& r : v) w.push_back(r.child.wall_s);
    return w;
  };
  auto list = [](const std::vector<double>& v) {
    std::string s;
    for (double x : v) s += (s.empty() ? "" : " ") + Format("%.2f", x);
    return s;
  };
  std::vector<double> vtk_walls, others;
  for (const auto& v : vtk) vtk_walls.push_back(v.wall_s);
  for (const auto& r : cr) others.push_back(r.child.others_cores());
  const double fc = kJobFrames / Median(walls(cr));
  const double fv = vtk_walls.empty() ? std::nan("") : kJobFrames / Median(vtk_walls);
  const double fe = enc.empty() ? std::nan("") : kJobFrames / Median(enc);
  std::printf("\nJob A, as job-a.py (wall time of whole processes, medians of %d)\n", opt.runs);
  std::printf(
      "  crashreel render  %s s   %.1f fps  (CPU %.1f ms/frame, peak %.0f MB, others %.2f cores)\n",
      list(walls(cr)).c_str(), fc, 1e3 * cr.front().child.cpu_s() / kJobFrames,
      cr.front().child.max_rss_mb, Median(others));
  if (!vtk_walls.empty())
    std::printf("  VTK peer          %s s   %.1f fps\n", list(vtk_walls).c_str(), fv);
  if (!enc.empty()) std::printf("  encode-only       %s s   %.1f fps\n", list(enc).c_str(), fe);
  std::printf(
      "job A: crashreel %.1f fps, VTK %.1f fps (x%.2f), encode-only %.1f fps (crashreel at x%.2f "
      "of it)\n",
      fc, fv, fc / fv, fe, fc / fe);
  double fhd = std::nan("");
  if (!hd.empty()) {
    fhd = kJobFrames / Median(walls(hd));
    std::printf("  1920x1080         %s s   %.1f fps\n", list(walls(hd)).c_str(), fhd);
  }

  // Breakdown: by difference of the draw stages (the caller's and llvmpipe's threads apart).
  std::map<std::string, std::map<std::string, double>> st;
  for (const auto& [name, fields] : Lines(stages.output, "stage ")) st[name] = fields;
  const auto ov = ParseFields(
      stages.output.substr(std::min(stages.output.size(), stages.output.find("overlay "))));
  const auto en = ParseFields(
      encode.output.substr(std::min(encode.output.size(), encode.output.find("encode "))));
  std::printf("\nwhere the time goes, CPU ms per frame (Job A, %d sample frames; one process)\n",
              kJobFrames / 3);
  std::printf("  %-44s %8s %8s %8s\n", "", "all", "caller", "llvmpipe");
  auto row = [&](const char* label, const char* hi, const char* lo) {
    auto get = [&](const char* s, const char* f) { return s && st.count(s) ? st[s][f] : 0.0; };
    std::printf("  %-44s %8.2f %8.2f %8.2f\n", label, get(hi, "cpu") - get(lo, "cpu"),
                get(hi, "caller") - get(lo, "caller"), get(hi, "llvmpipe") - get(lo, "llvmpipe"));
  };
  row("clear + copy-out (glFinish into the Image)", "copy", nullptr);
  row("geometry (fetch, transform, clip, cull)", "geometry", "copy");
  row("raster + depth (flat colour)", "raster", "geometry");
  row("lighting (fragment shader)", "lit", "raster");
  row("smooth lines (GL_LINE_SMOOTH; none in Job A)", "lit_lines_aa", "lit");
  row("edge smoothing (EdgeSmoother)", "all_aa", "lit_lines_aa");
  row("= frame drawn, anti-aliased", "all_aa", nullptr);
  std::printf("  %-44s %8.2f\n", "time-stamp overlay (demo's; not in Job A)",
              ov.count("cpu") ? ov.at("cpu") : 0.0);
  std::printf("  %-44s %8.2f\n", "RGBA -> YUV 4:2:0", en.count("convert") ? en.at("convert") : 0.0);
  std::printf("  %-44s %8.2f\n", "x264 medium crf 23, one thread",
              en.count("x264") ? en.at("x264") : 0.0);
  std::printf("  %-44s %8.2f   (%.1f fps alone)\n", "encode-only process CPU (OpenFrameSink)",
              en.count("cpu") ? en.at("cpu") : 0.0, en.count("fps") ? en.at("fps") : 0.0);
  const double draw_fps = st.count("all_aa") ? st["all_aa"]["fps"] : 0;
  std::printf("  render-only rate %.1f fps; llvmpipe's threads did %.0f %% of the drawing CPU\n",
              draw_fps,
              st.count("all_aa") && st["all_aa"]["cpu"] > 0
                  ? 100 * st["all_aa"]["llvmpipe"] / st["all_aa"]["cpu"]
                  : 0.0);

  const double still_median = Median(still);
  std::printf("\nstill  demo scene, 1920x1080, process start to exit: %s s, median %.3f s\n",
              list(still).c_str(), still_median);
  double rss_ratio = std::nan("");
  if (long_run) {
    double rss_short = 0;
    for (const auto& r : cr) rss_short = std::max(rss_short, r.child.max_rss_mb);
    rss_ratio = long_run->child.max_rss_mb / rss_short;
    std::printf("memory peak RSS 300 frames %.1f MB, 3000 frames %.1f MB: ratio %.3f (%s 1.1)\n",
                rss_short, long_run->child.max_rss_mb, rss_ratio,
                rss_ratio <= 1.1 ? "within" : "NOT within");
  }

  Figures f;
  f.Add("nproc", static_cast<double>(nproc), "%.0f");
  f.Add("antialias", opt.no_aa ? 0 : 1, "%.0f");
  f.Add("joba_crashreel_fps", fc);
  f.Add("joba_vtk_fps", fv);
  f.Add("joba_vtk_ratio", fc / fv, "%.3f");
  f.Add("joba_encode_only_fps", fe);
  f.Add("joba_encode_only_ratio", fc / fe, "%.3f");
  f.Add("joba_others_cores", Median(others));
  f.Add("joba_1080p_fps", fhd);
  for (const char* s : {"copy", "geometry", "raster", "lit", "lit_lines_aa", "all_aa"})
    if (st.count(s)) {
      f.Add(std::string("stage_") + s + "_cpu_ms", st[s]["cpu"], "%.3f");
      f.Add(std::string("stage_") + s + "_llvmpipe_ms", st[s]["llvmpipe"], "%.3f");
    }
  if (ov.count("cpu")) f.Add("overlay_cpu_ms", ov.at("cpu"), "%.3f");
  for (const char* k : {"convert", "x264", "cpu", "fps"})
    if (en.count(k)) f.Add(std::string("encode_") + k, en.at(k), "%.3f");
  f.Add("still_1080p_s_median", still_median, "%.3f");
  f.Add("peak_rss_ratio_3000_300", rss_ratio, "%.3f");
  f.Add("ok", ok ? 1 : 0, "%.0f");
  std::printf("\n");
  for (const auto& [key, value] : f.lines)
    std::printf("bench: %s=%s\n", key.c_str(), value.c_str());
  if (opt.keep) std::printf("kept %s\n", dir.path.c_str());
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace crashreel::bench

int main(int argc, char** argv) {
  try {
    return crashreel::bench::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "crashreel-bench: %s\n", e.what());
    return 2;
  }
}
