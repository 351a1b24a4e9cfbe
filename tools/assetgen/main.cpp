// crashreel-assetgen: writes the default assets (occupant segment geometry, seat, floor and the
// provisional example run) into a folder. `crashreel-assetgen assets` regenerates the
// checked-in set; tests compare a fresh generation with it.
//
// Segment data: GEBOD 50th-percentile male (ATB deck values) from
// ../shared/reference/occupant-and-criteria.md, inches. Issue 3 refines the shapes and the
// seated posture; issue 6 replaces the scripted provisional run by the simulation.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"
#include "tools/assetgen/primitives.hpp"
#include "tools/assetgen/writers.hpp"

namespace crashreel::assetgen {
namespace {

using Eigen::Vector3d;

Pose Pitch(double deg) { return Pose::FromBryant(Vector3d::Zero(), {0, deg * kDegToRad, 0}); }
Pose At(const Vector3d& p) { return {p, Eigen::Quaterniond::Identity()}; }

struct Segment {
  std::string name;
  std::string parent;  // empty for the root (lower torso)
  Vector3d joint_in_parent = Vector3d::Zero();
  Vector3d joint_in_child = Vector3d::Zero();
  std::string color;
  PolyMesh mesh;  // in the segment frame (origin at the mass centre), inches
};

PolyMesh EllipsoidAt(const Vector3d& semi, const Vector3d& centre, double pitch_deg, int slices,
                     int stacks) {
  PolyMesh m = Ellipsoid(semi, slices, stacks);
  m.Transform(At(centre) * Pitch(pitch_deg));
  return m;
}

Vector3d Mirror(Vector3d v) {
  v.y() = -v.y();
  return v;
}

PolyMesh Mirrored(PolyMesh m) {
  for (auto& v : m.vertices) v.y() = -v.y();
  for (auto& f : m.faces) std::reverse(f.begin(), f.end());  // keep outward winding
  return m;
}

std::vector<Segment> Occupant() {
  // The centre torso (CT) is folded into the lower torso: the waist joint moves to
  // pelvis-in-LT - pelvis-in-CT + waist-in-CT = (-0.82, 0, -5.32), CT's ellipsoid centre to
  // (0.94, 0, -4.49) + (-1.463, 0, 0.105). Feet fold into the lower legs, hands into forearms.
  std::vector<Segment> s;
  {
    PolyMesh lt = EllipsoidAt({4.718, 6.942, 4.322}, {-0.472, 0, 0.885}, 0, 32, 16);
    lt.Append(EllipsoidAt({4.389, 6.092, 3.341},
                          Vector3d(0.94, 0, -4.49) + Vector3d(-1.463, 0, 0.105), 0, 32, 16));
    s.push_back({"lower_torso", "", {}, {}, "#3a6ea5", lt});
  }
  s.push_back({"upper_torso",
               "lower_torso",
               {-0.82, 0, -5.32},
               {-0.32, 0, 6.99},
               "#4f86c6",
               EllipsoidAt({4.826, 6.451, 7.122}, {0, 0, -0.136}, 14.4, 32, 16)});
  s.push_back({"neck",
               "upper_torso",
               {-0.27, 0, -7.26},
               {-0.93, 0, 1.46},
               "#e0b080",
               EllipsoidAt({2.402, 2.402, 4.384}, {-0.480, 0, 1.179}, 0, 20, 10)});
  s.push_back({"head",
               "neck",
               {1.01, 0, -2.51},
               {-0.83, 0, 1.93},
               "#f0c090",
               EllipsoidAt({3.912, 3.071, 5.683}, {-2.224, 0, -0.346}, 36, 32, 16)});
  for (int side = 0; side < 2; ++side) {
    const bool right = side == 0;
    const std::string prefix = right ? "right_" : "left_";
    auto m = [&](const Vector3d& v) { return right ? v : Mirror(v); };
    auto mesh = [&](PolyMesh p) { return right ? p : Mirrored(p); };
    PolyMesh leg = EllipsoidAt({2.329, 2.329, 10.257}, {0.932, -1.152, 0.923}, 0, 20, 12);
    // The foot at the ankle, turned forward (its long axis is z in the ATB frame).
    PolyMesh foot = EllipsoidAt({1.390, 1.922, 5.323}, {-0.016, -0.659, 0}, 8.4, 16, 10);
    foot.Transform(At({0.39, -0.76, 9.78}) * Pitch(90) * At(-Vector3d(1.37, -0.33, -2.76)));
    leg.Append(foot);
    s.push_back({prefix + "thigh", "lower_torso", m({-0.51, 2.14, 1.52}), m({-0.32, -1.96, -7.55}),
                 "#5a8f4e",
                 mesh(EllipsoidAt({3.372, 3.372, 11.729}, {0, -0.327, 0.498}, 0, 24, 12))});
    s.push_back({prefix + "lower_leg", prefix + "thigh", m({-0.23, 0.38, 9.80}),
                 m({0.67, -0.58, -6.91}), "#6fa862", mesh(leg)});
    s.push_back({prefix + "upper_arm", "upper_torso", m({-0.96, 6.57, -4.35}),
                 m({0.52, -0.22, -5.22}), "#c96f4a",
                 mesh(EllipsoidAt({1.973, 1.973, 6.602}, {0, -0.220, -0.588}, 0, 20, 12))});
    s.push_back({prefix + "forearm", prefix + "upper_arm", m({-0.64, -0.41, 5.04}),
                 m({-0.51, 0.30, -7.08}), "#d98a66",
                 mesh(EllipsoidAt({1.764, 1.764, 8.633}, {0, 0.609, 0.571}, 0, 20, 12))});
  }
  return s;
}

// Pitch angles (deg, about y, positive leans back / swings a limb forward-up) of each joint.
using Posture = std::map<std::string, double>;

// Segment poses in the sled frame from the root pose and the joint pitches.
std::map<std::string, Pose> Kinematics(const std::vector<Segment>& segments, const Pose& root,
                                       const Posture& joint) {
  std::map<std::string, Pose> x;
  for (const Segment& seg : segments) {
    if (seg.parent.empty()) {
      x[seg.name] = root;
      continue;
    }
    const double angle = joint.count(seg.name) ? joint.at(seg.name) : 0.0;
    x[seg.name] =
        x.at(seg.parent) * At(seg.joint_in_parent) * Pitch(angle) * At(-seg.joint_in_child);
  }
  return x;
}

double Smooth(double t, double t0, double t1) {
  const double s = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
  return s * s * (3 - 2 * s);
}

std::string Fixed(double v, int digits) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits,
                std::abs(v) < 0.5 * std::pow(10, -digits) ? 0.0 : v);
  return buffer;
}

std::string PoseRow(double t, const std::string& name, const Pose& x) {
  const BryantAngles a = MatrixToBryant(x.q.toRotationMatrix());
  return Fixed(t, 3) + "," + name + "," + Fixed(x.p.x(), 4) + "," + Fixed(x.p.y(), 4) + "," +
         Fixed(x.p.z(), 4) + "," + Fixed(a.phi1 / kDegToRad, 3) + "," +
         Fixed(a.phi2 / kDegToRad, 3) + "," + Fixed(a.phi3 / kDegToRad, 3) + "\n";
}

void Generate(const std::filesystem::path& dir) {
  const std::vector<Segment> occupant = Occupant();
  const std::string male = "occupants/50th-male/";
  std::string yaml_obj =
      "# 50th-percentile male, 12 SOM-LA/TA segments (generated by crashreel-assetgen)\n"
      "units: in\nsegments:\n";
  std::string yaml_dxf = yaml_obj;
  std::size_t triangles = 0;
  for (const Segment& seg : occupant) {
    WriteText((dir / male / "obj" / (seg.name + ".obj")).string(),
              ObjText(seg.mesh,
                      seg.name + ", segment frame: origin at the mass centre, SAE axes, inches"));
    WriteText((dir / male / "dxf" / (seg.name + ".dxf")).string(),
              DxfPolyfaceText(seg.mesh, seg.name));
    yaml_obj += "  " + seg.name + ": { geometry: obj/" + seg.name + ".obj, color: \"" + seg.color +
                "\" }\n";
    yaml_dxf += "  " + seg.name + ": { geometry: dxf/" + seg.name + ".dxf, color: \"" + seg.color +
                "\" }\n";
    triangles += seg.mesh.TriangleCount();
  }
  WriteText((dir / male / "occupant.yaml").string(), yaml_obj);
  WriteText((dir / male / "occupant-dxf.yaml").string(), yaml_dxf);

  // Seat in the sled frame (inches): origin on the floor below the seat back's foot, x
  // forward. Pan cushion top 17 in above the floor.
  PolyMesh seat;
  {
    PolyMesh pan = Box({9, 9, 2});
    pan.Transform(At({9.5, 0, -15}));
    seat.Append(pan);
    PolyMesh back = Box({2, 9, 13});
    back.Transform(At({0, 0, -17}) * Pitch(12) * At({-2, 0, -13}));
    seat.Append(back);
    for (double x : {2.0, 16.0})
      for (double y : {-8.0, 8.0}) {
        PolyMesh leg = Cylinder(0.6, 0.6, 6.5, 12);
        leg.Transform(At({x, y, -6.5}));
        seat.Append(leg);
      }
    PolyMesh beam = Cylinder(0.8, 0.8, 9.5, 12);
    beam.Transform(At({9.5, 0, -13}) * Pose::FromBryant(Vector3d::Zero(), {kPi / 2, 0, 0}));
    seat.Append(beam);
  }
  WriteText((dir / "seats/seat.obj").string(), ObjText(seat, "passenger seat, sled frame, inches"));
  PolyMesh floor = Box({24, 15, 0.25});
  floor.Transform(At({14, 0, 0.25}));
  WriteText((dir / "seats/floor.obj").string(), ObjText(floor, "sled floor, top at z = 0, inches"));

  // The provisional run: a scripted jack-knife over the lap belt on an ideal FAR 25.562 Test 2
  // triangle (16 g peak at 90 ms, 44 ft/s). Not physics: issue 6 replaces it.
  const double g_in = 386.088;  // in/s^2
  const double dv = 44 * 12, peak = 16 * g_in, rise = 0.09, duration = 2 * dv / peak;
  std::string poses = "time_s,segment,x_in,y_in,z_in,phi1_deg,phi2_deg,phi3_deg\n";
  std::string sled = poses;
  double x_sled = 0, v_sled = dv;
  const double dt = 0.001;
  for (int k = 0; k <= 250; ++k) {
    const double t = k * dt;
    if (k % 2 == 0) {
      const double flex = Smooth(t, 0.03, 0.14) - 0.25 * Smooth(t, 0.15, 0.25);
      const double slide = 3.0 * Smooth(t, 0.02, 0.12);
      Posture p = {{"upper_torso", -2 - 55 * flex},
                   {"neck", -10 - 15 * flex},
                   {"head", -20 * flex},
                   {"right_thigh", 82 - 12 * flex},
                   {"left_thigh", 82 - 12 * flex},
                   {"right_lower_leg", -72 + 20 * flex},
                   {"left_lower_leg", -72 + 20 * flex},
                   {"right_upper_arm", 20 + 60 * flex},
                   {"left_upper_arm", 20 + 60 * flex},
                   {"right_forearm", 55 - 20 * flex},
                   {"left_forearm", 55 - 20 * flex}};
      const Pose root =
          Pose::FromBryant({6 + slide, 0, -21.6 + 0.4 * flex}, {0, (12 - 8 * flex) * kDegToRad, 0});
      const auto x = Kinematics(occupant, root, p);
      for (const Segment& seg : occupant) poses += PoseRow(t, seg.name, x.at(seg.name));
      sled += PoseRow(t, "sled", At({x_sled, 0, 0}));
    }
    // Sled deceleration (ideal triangle), integrated exactly enough at 1 ms for a picture.
    const double a = t < rise       ? peak * t / rise
                     : t < duration ? peak * (duration - t) / (duration - rise)
                                    : 0;
    x_sled += v_sled * dt - 0.5 * a * dt * dt;
    v_sled = std::max(0.0, v_sled - a * dt);
  }
  WriteText((dir / "runs/provisional/poses.csv").string(), poses);
  WriteText((dir / "runs/provisional/sled.csv").string(), sled);
  std::cerr << "crashreel-assetgen: " << occupant.size() << " segments, " << triangles
            << " triangles\n";
}

}  // namespace
}  // namespace crashreel::assetgen

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: crashreel-assetgen ASSET_DIR\n";
    return 1;
  }
  try {
    crashreel::assetgen::Generate(argv[1]);
  } catch (const crashreel::Error& e) {
    std::cerr << "crashreel-assetgen: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
