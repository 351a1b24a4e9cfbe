// An OpenSim movie against the same movie as a native crashreel scene (issue 15: "a 1000-frame
// OpenSim movie at 720p renders at the same rate as a crashreel scene of the same triangle
// count"). In a temporary folder it writes
//   - osim.yaml: an OpenSim 4 model of 11 bodies (a 6-coordinate CustomJoint pelvis, Ball,
//     Gimbal, Universal and Pin joints, CustomJoint knees whose tibia slides along SimmSplines
//     of the knee angle, as gait models do), one ASCII .vtp ellipsoid per body (about 100k
//     triangles in all), moved by a 1000-row .mot (30 Hz, degrees);
//   - native.yaml: the same meshes as OBJ files, the segments of an occupant.yaml, moved by a
//     pose CSV holding the poses the model's tree gives for that motion (ReadRunFile with the
//     model, written by FormatPoseCsv);
// both with the same camera, 1280x720, 30 fps, slowdown 1 (1000 frames). Then it runs
// `crashreel render SCENE -o x.mp4 --quiet` as fresh processes, the two scenes alternating,
// and prints the medians of wall and CPU time (user + system of the child, wait4) of each, their
// ratios, and both scenes' triangle counts as the loader reports them. In this process it also
// times the model's read, the motion put through its tree, and loading each scene (everything
// before the first frame). It asserts nothing.
//   build/crashreel-opensim-bench [--dir DIR] [--runs N] [--frames F] [--keep]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/opensim_model.hpp"
#include "io/pose_csv.hpp"
#include "io/run_file.hpp"
#include "io/vtp.hpp"
#include "pipeline/scene_setup.hpp"
#include "tools/bench/timing.hpp"
#include "tools/crashreel/heap.hpp"

namespace {

using namespace crashreel;
namespace fs = std::filesystem;
using Eigen::Vector3d;

void Write(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}
std::string Vec(const Vector3d& v) { return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z()); }

// An ellipsoid of semi-axes r about `centre` (a body's frame, metres): `slices` around y,
// `stacks` bands pole to pole; 2 slices (stacks - 1) triangles. Points rounded to 1 um so the
// .vtp and the .obj hold the same numbers.
VtpData Ellipsoid(const Vector3d& r, const Vector3d& centre, int slices, int stacks) {
  VtpData d;
  const double pi = std::acos(-1.0);
  auto put = [&](const Vector3d& p) {
    d.points.push_back(((p + centre) * 1e6).array().round().matrix() / 1e6);
  };
  put({0, r.y(), 0});  // top pole
  for (int i = 1; i < stacks; ++i) {
    const double a = pi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double b = 2 * pi * j / slices;
      put({r.x() * std::sin(a) * std::cos(b), r.y() * std::cos(a),
           r.z() * std::sin(a) * std::sin(b)});
    }
  }
  put({0, -r.y(), 0});  // bottom pole
  const auto ring = [&](int i, int j) {
    return static_cast<std::uint32_t>(1 + (i - 1) * slices + (j % slices));
  };
  const auto bottom = static_cast<std::uint32_t>(d.points.size() - 1);
  for (int j = 0; j < slices; ++j) d.polys.push_back({0, ring(1, j + 1), ring(1, j)});
  for (int i = 1; i + 1 < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      d.polys.push_back({ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)});
      d.polys.push_back({ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)});
    }
  for (int j = 0; j < slices; ++j)
    d.polys.push_back({bottom, ring(stacks - 1, j), ring(stacks - 1, j + 1)});
  return d;
}

std::string ObjText(const VtpData& d) {
  std::string s = "# the same mesh as the .vtp beside it\n";
  char b[96];
  for (const Vector3d& p : d.points) {
    std::snprintf(b, sizeof b, "v %.6f %.6f %.6f\n", p.x(), p.y(), p.z());
    s += b;
  }
  for (const auto& f : d.polys) {
    std::snprintf(b, sizeof b, "f %u %u %u\n", f[0] + 1, f[1] + 1, f[2] + 1);
    s += b;
  }
  return s;
}

struct BodyDef {
  std::string name, parent;   // parent "" is ground
  Vector3d in_parent, radii;  // joint location in the parent; the mesh's semi-axes
  Vector3d color;
  std::string joint, coords;  // joint type; its <Coordinate>s and any SpatialTransform
  std::string spatial;
};

std::string Coordinate(const std::string& name, double lo, double hi) {
  return "          <Coordinate name=\"" + name + "\"><default_value>0</default_value><range>" +
         Num(lo) + " " + Num(hi) + "</range></Coordinate>\n";
}

std::string Axis(const char* name, const std::string& coordinate, const char* axis,
                 const std::string& function) {
  return std::string("          <TransformAxis name=\"") + name + "\"><coordinates>" + coordinate +
         "</coordinates><axis>" + axis + "</axis>" + function + "</TransformAxis>\n";
}
const std::string kLinear =
    "<LinearFunction name=\"function\"><coefficients>1 0</coefficients></LinearFunction>";
const std::string kZero = "<Constant name=\"function\"><value>0</value></Constant>";

// The pelvis's 6 coordinates (as gait2392's ground_pelvis) and a knee whose tibia slides along
// SimmSplines of the knee angle (radians -> metres, as gait2392's knee_r).
std::string PelvisTransform() {
  return "        <SpatialTransform>\n" + Axis("rotation1", "pelvis_tilt", "0 0 1", kLinear) +
         Axis("rotation2", "pelvis_list", "1 0 0", kLinear) +
         Axis("rotation3", "pelvis_rotation", "0 1 0", kLinear) +
         Axis("translation1", "pelvis_tx", "1 0 0", kLinear) +
         Axis("translation2", "pelvis_ty", "0 1 0", kLinear) +
         Axis("translation3", "pelvis_tz", "0 0 1", kLinear) + "        </SpatialTransform>\n";
}
std::string KneeTransform(const std::string& q) {
  const std::string x =
      "<x>-2.0944 -1.74533 -1.39626 -1.0472 -0.698132 -0.349066 -0.174533 "
      "0.197344 0.337395 0.490178 1.52146 2.0944</x>";
  return "        <SpatialTransform>\n" + Axis("rotation1", "", "1 0 0", kZero) +
         Axis("rotation2", "", "0 1 0", kZero) + Axis("rotation3", q.c_str(), "0 0 1", kLinear) +
         Axis("translation1", q.c_str(), "1 0 0",
              "<SimmSpline name=\"function\">" + x +
                  "<y>-0.0032 0.00179 0.00411 0.0041 0.00212 -0.001 -0.0031 -0.005227 "
                  "-0.005435 -0.005574 -0.005435 -0.00525</y></SimmSpline>") +
         Axis("translation2", q.c_str(), "0 1 0",
              "<SimmSpline name=\"function\">" + x +
                  "<y>-0.4226 -0.4082 -0.399 -0.3976 -0.3966 -0.3985 -0.4 -0.4 -0.4 -0.4 "
                  "-0.4 -0.4</y></SimmSpline>") +
         Axis("translation3", "", "0 0 1", kZero) + "        </SpatialTransform>\n";
}

std::vector<BodyDef> Bodies() {
  const Vector3d suit(0.25, 0.4, 0.75), skin(0.93, 0.75, 0.6), legs(0.3, 0.5, 0.3);
  const double pi = std::acos(-1.0);
  std::vector<BodyDef> b = {
      {"pelvis",
       "",
       {0, 0.95, 0},
       {0.12, 0.09, 0.16},
       suit,
       "CustomJoint",
       Coordinate("pelvis_tilt", -pi / 2, pi / 2) + Coordinate("pelvis_list", -pi / 2, pi / 2) +
           Coordinate("pelvis_rotation", -pi / 2, pi / 2) + Coordinate("pelvis_tx", -5, 5) +
           Coordinate("pelvis_ty", -1, 2) + Coordinate("pelvis_tz", -3, 3),
       PelvisTransform()},
      {"torso",
       "pelvis",
       {-0.03, 0.08, 0},
       {0.11, 0.28, 0.17},
       suit,
       "BallJoint",
       Coordinate("lumbar_x", -pi, pi) + Coordinate("lumbar_y", -pi, pi) +
           Coordinate("lumbar_z", -pi, pi),
       ""},
      {"head",
       "torso",
       {0, 0.55, 0},
       {0.09, 0.12, 0.08},
       skin,
       "GimbalJoint",
       Coordinate("neck_x", -pi, pi) + Coordinate("neck_y", -pi, pi) +
           Coordinate("neck_z", -pi, pi),
       ""},
  };
  for (const char* side : {"r", "l"}) {
    const std::string s = side;
    const double z = s == "r" ? 0.2 : -0.2;
    b.push_back({"humerus_" + s,
                 "torso",
                 {0, 0.45, z},
                 {0.045, 0.15, 0.045},
                 suit,
                 "UniversalJoint",
                 Coordinate("shoulder_x_" + s, -pi, pi) + Coordinate("shoulder_y_" + s, -pi, pi),
                 ""});
    b.push_back({"ulna_" + s,
                 "humerus_" + s,
                 {0, -0.29, 0},
                 {0.04, 0.14, 0.04},
                 skin,
                 "PinJoint",
                 Coordinate("elbow_" + s, 0, 2.6),
                 ""});
    b.push_back({"femur_" + s,
                 "pelvis",
                 {-0.07, -0.07, z * 0.4},
                 {0.07, 0.2, 0.07},
                 legs,
                 "BallJoint",
                 Coordinate("hip_x_" + s, -pi, pi) + Coordinate("hip_y_" + s, -pi, pi) +
                     Coordinate("hip_z_" + s, -pi, pi),
                 ""});
    b.push_back({"tibia_" + s,
                 "femur_" + s,
                 {0, 0, 0},
                 {0.05, 0.2, 0.05},
                 legs,
                 "CustomJoint",
                 Coordinate("knee_" + s, -2.0944, 0.174533),
                 KneeTransform("knee_" + s)});
  }
  return b;
}

std::string Model(const std::vector<BodyDef>& bodies) {
  std::string bodyset, jointset;
  for (const BodyDef& b : bodies) {
    char color[80];
    std::snprintf(color, sizeof color, "%.3f %.3f %.3f", b.color.x(), b.color.y(), b.color.z());
    bodyset += "      <Body name=\"" + b.name +
               "\"><mass>5</mass><mass_center>0 0 0</mass_center>"
               "<inertia>0.1 0.1 0.1 0 0 0</inertia>\n        <attached_geometry><Mesh name=\"" +
               b.name + "_mesh\"><scale_factors>1 1 1</scale_factors><Appearance><color>" + color +
               "</color></Appearance><mesh_file>" + b.name +
               ".vtp</mesh_file></Mesh></attached_geometry></Body>\n";
    const std::string parent = b.parent.empty() ? "/ground" : "/bodyset/" + b.parent;
    const std::string j = b.name + "_joint";
    jointset += "      <" + b.joint + " name=\"" + j + "\"><socket_parent_frame>" + j +
                "_parent</socket_parent_frame><socket_child_frame>" + j +
                "_child</socket_child_frame>\n        <coordinates>\n" + b.coords +
                "        </coordinates>\n" + b.spatial +
                "        <frames>\n          <PhysicalOffsetFrame name=\"" + j +
                "_parent\"><socket_parent>" + parent + "</socket_parent><translation>" +
                Vec(b.in_parent) +
                "</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>\n"
                "          <PhysicalOffsetFrame name=\"" +
                j + "_child\"><socket_parent>/bodyset/" + b.name +
                "</socket_parent><translation>0 0 0</translation><orientation>0 0 0"
                "</orientation></PhysicalOffsetFrame>\n        </frames>\n      </" +
                b.joint + ">\n";
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
         "<!-- crashreel-opensim-bench: 11 bodies, one .vtp each -->\n"
         "<OpenSimDocument Version=\"40000\">\n  <Model name=\"opensim_bench\">\n"
         "    <Ground name=\"ground\"/>\n    <BodySet name=\"bodyset\"><objects>\n" +
         bodyset + "    </objects></BodySet>\n    <JointSet name=\"jointset\"><objects>\n" +
         jointset + "    </objects></JointSet>\n  </Model>\n</OpenSimDocument>\n";
}

// `frames` rows at 30 Hz: a walk-like motion of every coordinate (degrees, metres).
std::string Motion(int frames) {
  std::vector<std::string> names = {"pelvis_tilt", "pelvis_list", "pelvis_rotation", "pelvis_tx",
                                    "pelvis_ty",   "pelvis_tz",   "lumbar_x",        "lumbar_y",
                                    "lumbar_z",    "neck_x",      "neck_y",          "neck_z"};
  for (const char* s : {"r", "l"})
    for (const char* c :
         {"shoulder_x_", "shoulder_y_", "elbow_", "hip_x_", "hip_y_", "hip_z_", "knee_"})
      names.push_back(std::string(c) + s);
  std::string out = "Coordinates\nversion=1\nnRows=" + std::to_string(frames) +
                    "\nnColumns=" + std::to_string(names.size() + 1) +
                    "\ninDegrees=yes\nendheader\ntime";
  for (const std::string& n : names) out += "\t" + n;
  out += "\n";
  const double pi = std::acos(-1.0);
  char b[32];
  for (int k = 0; k < frames; ++k) {
    const double t = k / 30.0, w = 2 * pi * t / 1.2;  // a 1.2 s gait cycle
    out += Num(t);
    for (std::size_t c = 0; c < names.size(); ++c) {
      const std::string& n = names[c];
      const double phase = n.back() == 'l' ? pi : 0.0;
      double v = 10 * std::sin(w + 0.3 * static_cast<double>(c));  // degrees
      if (n == "pelvis_tx") v = 0.05 * std::sin(w);                // walking on the spot
      if (n == "pelvis_ty") v = 0.02 * std::sin(2 * w);
      if (n == "pelvis_tz") v = 0.0;
      if (n.rfind("knee_", 0) == 0) v = -5 - 55 * (0.5 + 0.5 * std::sin(w + phase));
      if (n.rfind("elbow_", 0) == 0) v = 20 + 30 * (0.5 + 0.5 * std::sin(w + phase));
      if (n.rfind("hip_z_", 0) == 0) v = 30 * std::sin(w + phase);
      std::snprintf(b, sizeof b, "\t%.6f", v);
      out += b;
    }
    out += "\n";
  }
  return out;
}

std::string Hex(const Vector3d& c) {
  char b[16];
  const auto byte = [](double v) {
    return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255));
  };
  std::snprintf(b, sizeof b, "#%02x%02x%02x", byte(c.x()), byte(c.y()), byte(c.z()));
  return b;
}

// What the two scenes share: camera, view and output.
const char* kCommon =
    "view: { mode: shaded }\n"
    "camera: { preset: iso }\n"
    "output: { size: [1280, 720], fps: 30, slowdown: 1 }\n";

struct ChildTiming {
  double wall_ms = 0, cpu_ms = 0;
  bool ok = false;
};

// Runs `argv` as a fresh process (stdout to /dev/null); wall time and the child's user + system.
ChildTiming RunChild(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* null = std::freopen("/dev/null", "w", stdout);
    (void)null;
    ::execv(argv[0], argv.data());
    std::_Exit(127);
  }
  int status = 0;
  rusage u{};
  ::wait4(pid, &status, 0, &u);
  ChildTiming t;
  t.wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const auto ms = [](const timeval& v) {
    return static_cast<double>(v.tv_sec) * 1e3 + static_cast<double>(v.tv_usec) / 1e3;
  };
  t.cpu_ms = ms(u.ru_utime) + ms(u.ru_stime);
  t.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return t;
}

double MedianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// A scene as crashreel loads it: its meshes' triangles, meshes and movie frames.
struct SceneCounts {
  std::size_t triangles = 0, meshes = 0;
  std::int64_t frames = 0;
};
SceneCounts Count(const fs::path& scene) {
  const pipeline::LoadedScene s = pipeline::LoadSceneFiles(scene);
  SceneCounts c;
  for (const pipeline::GeometryInfo& g : s.geometry) c.triangles += g.triangles;
  c.meshes = s.geometry.size();
  c.frames = s.timeline().FrameCount();
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  ConfigureHeap();  // as crashreel's main does
  fs::path dir = "/tmp";
  int runs = 3, frames = 1000;
  bool keep = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "--dir" && more) {
      dir = argv[++i];
    } else if (a == "--runs" && more) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--frames" && more) {
      frames = std::max(2, std::atoi(argv[++i]));
    } else if (a == "--keep") {
      keep = true;
    } else {
      std::fprintf(stderr,
                   "usage: crashreel-opensim-bench [--dir DIR] [--runs N] [--frames F] [--keep]\n");
      return 2;
    }
  }
  const fs::path work = dir / ("crashreel-opensim-bench-" + std::to_string(::getpid()));
  fs::create_directories(work);

  // The model, its meshes (as .vtp for the model, .obj for the occupant) and the motion.
  const std::vector<BodyDef> bodies = Bodies();
  std::string occupant =
      "# the OpenSim bench model's bodies as segments (body frames, metres)\n"
      "units: m\nsegments:\n";
  for (const BodyDef& b : bodies) {
    // 96 slices x 48 stacks: 9024 triangles per body, 99264 in all.
    // The torso and head stand up from their joints, the limbs hang down, the pelvis sits on it.
    const double up = b.name == "torso" || b.name == "head" ? 1.0 : b.name == "pelvis" ? 0.0 : -1.0;
    const VtpData mesh = Ellipsoid(b.radii, {0, up * b.radii.y(), 0}, 96, 48);
    Write(work / (b.name + ".vtp"), FormatVtp(mesh));
    Write(work / (b.name + ".obj"), ObjText(mesh));
    occupant +=
        "  " + b.name + ": { geometry: " + b.name + ".obj, color: \"" + Hex(b.color) + "\" }\n";
  }
  Write(work / "bench.osim", Model(bodies));
  Write(work / "walk.mot", Motion(frames));
  Write(work / "occupant.yaml", occupant);
  Write(work / "osim.yaml", std::string("# the OpenSim model moved by its motion\n"
                                        "model: bench.osim\nposes: walk.mot\n") +
                                kCommon);

  // The poses the model's tree gives for the motion, as a crashreel pose file.
  RunFileOptions options;
  options.model = work / "bench.osim";
  Run run;
  const bench::Timing evaluate =
      bench::Median(runs, [&] { run = ReadRunFile(work / "walk.mot", options); });
  const bench::Timing model_read =
      bench::Median(runs, [&] { (void)ReadOsimModel(work / "bench.osim"); });
  Write(work / "poses.csv", FormatPoseCsv(run.poses, {"m", "deg"}));
  Write(work / "native.yaml", std::string("# the same meshes and poses as a crashreel scene\n"
                                          "occupant: occupant.yaml\nposes: poses.csv\n") +
                                  kCommon);

  const SceneCounts osim_scene = Count(work / "osim.yaml"), native = Count(work / "native.yaml");
  const std::int64_t frame_count = native.frames;
  std::printf(
      "opensim bench: %zu bodies, %zu poses each; 1280x720, %lld frames (OpenSim scene "
      "%lld)\n",
      run.poses.segments.size(), run.poses.segments.begin()->second.times.size(),
      static_cast<long long>(native.frames), static_cast<long long>(osim_scene.frames));
  std::printf("  triangles: OpenSim scene %zu in %zu meshes, native scene %zu in %zu meshes\n",
              osim_scene.triangles, osim_scene.meshes, native.triangles, native.meshes);
  std::fflush(stdout);

  // Loading each scene in this process (model or occupant, meshes, poses; no rendering).
  const bench::Timing osim_load =
      bench::Median(runs, [&] { (void)pipeline::LoadSceneFiles(work / "osim.yaml"); });
  const bench::Timing native_load =
      bench::Median(runs, [&] { (void)pipeline::LoadSceneFiles(work / "native.yaml"); });

  const fs::path self = fs::canonical("/proc/self/exe");
  const std::string crashreel = (self.parent_path() / "crashreel").string();
  std::vector<double> osim_wall, osim_cpu, native_wall, native_cpu;
  int failures = 0;
  for (int r = 0; r < runs; ++r) {
    // Alternating, the first of each pair swapped every round.
    for (int k = 0; k < 2; ++k) {
      const bool osim = (k == 0) == (r % 2 == 0);
      const std::string scene = (work / (osim ? "osim.yaml" : "native.yaml")).string();
      const std::string out = (work / (osim ? "osim.mp4" : "native.mp4")).string();
      const ChildTiming t = RunChild({crashreel, "render", scene, "-o", out, "--quiet"});
      failures += !t.ok;
      (osim ? osim_wall : native_wall).push_back(t.wall_ms);
      (osim ? osim_cpu : native_cpu).push_back(t.cpu_ms);
      std::printf("  round %d %-7s %8.0f ms wall, %8.0f ms cpu%s\n", r + 1,
                  osim ? "opensim" : "native", t.wall_ms, t.cpu_ms, t.ok ? "" : "  [FAILED]");
      std::fflush(stdout);
    }
  }
  const double ow = MedianOf(osim_wall), oc = MedianOf(osim_cpu);
  const double nw = MedianOf(native_wall), nc = MedianOf(native_cpu);
  const double fc = static_cast<double>(frame_count);
  std::printf("  crashreel render (fresh process, start to exit), medians of %d runs:\n", runs);
  std::printf("    OpenSim scene  %8.0f ms wall (%5.1f fps), %8.0f ms cpu (%6.2f ms/frame)\n", ow,
              fc / ow * 1e3, oc, oc / fc);
  std::printf("    native scene   %8.0f ms wall (%5.1f fps), %8.0f ms cpu (%6.2f ms/frame)\n", nw,
              fc / nw * 1e3, nc, nc / fc);
  std::printf("    OpenSim / native: wall %.3f, cpu %.3f\n", ow / nw, oc / nc);
  std::printf(
      "  in this process: model read %.1f ms (cpu %.1f); motion through the tree (ReadRunFile "
      "with the model) %.1f ms (cpu %.1f)%s\n",
      model_read.wall_ms, model_read.cpu_ms, evaluate.wall_ms, evaluate.cpu_ms,
      failures ? "  [FAILED RUNS]" : "");
  std::printf(
      "  in this process: LoadSceneFiles %.0f ms (cpu %.0f) for the OpenSim scene (.osim, .vtp, "
      ".mot), %.0f ms (cpu %.0f) for the native one (occupant.yaml, .obj, pose CSV)\n",
      osim_load.wall_ms, osim_load.cpu_ms, native_load.wall_ms, native_load.cpu_ms);
  std::printf(
      "bench: opensim_triangles=%zu\nbench: native_triangles=%zu\nbench: opensim_frames=%lld\n"
      "bench: opensim_render_ms=%.0f\nbench: opensim_render_cpu_ms=%.0f\n"
      "bench: native_render_ms=%.0f\nbench: native_render_cpu_ms=%.0f\n"
      "bench: opensim_native_wall_ratio=%.3f\nbench: opensim_native_cpu_ratio=%.3f\n"
      "bench: opensim_load_ms=%.0f\nbench: native_load_ms=%.0f\n",
      osim_scene.triangles, native.triangles, static_cast<long long>(frame_count), ow, oc, nw, nc,
      ow / nw, oc / nc, osim_load.wall_ms, native_load.wall_ms);
  if (keep)
    std::printf("kept %s\n", work.c_str());
  else
    fs::remove_all(work);
  return failures == 0 ? 0 : 1;
}
