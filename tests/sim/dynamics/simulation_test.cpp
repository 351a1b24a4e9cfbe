// Verification of the sled-occupant core (issue 6's list): energy, momentum, statics, a
// pendulum, a dropped ellipsoid, step halving, and the pulse as sled motion vs pseudo-force.
#include "sim/dynamics/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace crashreel::dynamics {
namespace {

SimulationConfig Far25Test2() {
  SimulationConfig c;
  const NamedPulse* row = FindNamedPulse("far25-562-test2");
  c.sled.pulse =
      Pulse::IdealTriangle(row->delta_v_ft_s * 12 * kInch, row->peak_g, row->time_to_peak_s);
  c.sled.initial_speed = row->delta_v_ft_s * 12 * kInch;
  return c;
}

// The peak magnitude of a channel in `unit` ("g", "lb").
double Peak(const RunResult& r, const std::string& name, const char* unit) {
  const Channel* c = r.Find(name);
  EXPECT_NE(c, nullptr) << name;
  double p = 0;
  for (double v : c->In(unit)) p = std::max(p, std::abs(v));
  return p;
}

TEST(Simulation, Far25Test2Runs) {
  const RunResult r = Simulate(Far25Test2());
  const HicResult hic = SimpleHic(r.channel_time->times, r.Find("head_ar")->In("g"), 0.036);
  std::printf(
      "peak head %.1f g, chest %.1f g, pelvis %.1f g, lap %.0f lb, lumbar %.0f lb, HIC36 %.0f "
      "(%.3f-%.3f), excursion %.1f in, strike %d %s at %.3f s %.1f ft/s, energy residual %.2e\n",
      Peak(r, "head_ar", "g"), Peak(r, "chest_ar", "g"), Peak(r, "pelvis_ar", "g"),
      Peak(r, "lap_belt", "lb"), Peak(r, "lumbar_compression", "lb"), hic.value, hic.t1, hic.t2,
      r.head_excursion / kInch, r.head_strike.happened, r.head_strike.with.c_str(),
      r.head_strike.time, r.head_strike.speed / (12 * kInch), r.energy_error);
  EXPECT_GT(Peak(r, "lap_belt", "lb"), 500);
}

// The kinematics a lap-belted occupant must show under 16 g (the numbers of issue 6's review):
// the pelvis held by the belt rotates tens of degrees, not a hundred; the thighs stay on the
// pan; the upper body jack-knifes forward over the belt and the head travels forward and down.
struct Motion {
  double pelvis_rotation_deg = 0, min_thigh_pitch_deg = 1e9, min_chest_pitch_deg = 1e9;
  double head_forward_in = 0, head_drop_in = 0;
};
Motion MotionOf(const RunResult& r) {
  constexpr double kDeg = 180 / 3.14159265358979323846;
  auto index = [&](const std::string& n) {
    for (std::size_t i = 0; i < r.segment_names.size(); ++i)
      if (r.segment_names[i] == n) return i;
    ADD_FAILURE() << n;
    return std::size_t{0};
  };
  const std::size_t pelvis = index("lower_torso"), chest = index("upper_torso"),
                    head = index("head"), thigh = index("right_thigh");
  Motion m;
  for (std::size_t k = 0; k < r.pose_times.size(); ++k) {
    m.pelvis_rotation_deg = std::max(
        m.pelvis_rotation_deg, std::abs(r.pose_pitch[k][pelvis] - r.pose_pitch[0][pelvis]) * kDeg);
    m.min_thigh_pitch_deg = std::min(m.min_thigh_pitch_deg, r.pose_pitch[k][thigh] * kDeg);
    m.min_chest_pitch_deg = std::min(m.min_chest_pitch_deg, r.pose_pitch[k][chest] * kDeg);
    const Eigen::Vector2d d = r.pose_position[k][head] - r.pose_position[0][head];
    m.head_forward_in = std::max(m.head_forward_in, d.x() / kInch);
    m.head_drop_in = std::max(m.head_drop_in, d.y() / kInch);  // z down
  }
  std::printf(
      "pelvis rotation %.1f deg, thigh pitch >= %.1f deg, chest pitch down to %.1f deg, head "
      "%.1f in forward, %.1f in down\n",
      m.pelvis_rotation_deg, m.min_thigh_pitch_deg, m.min_chest_pitch_deg, m.head_forward_in,
      m.head_drop_in);
  return m;
}

TEST(Simulation, LapBeltedOccupantJackKnifesWithoutRollingThePelvis) {
  SimulationConfig c = Far25Test2();
  c.front = FrontKind::kNone;
  const RunResult r = Simulate(c);
  const Motion m = MotionOf(r);
  EXPECT_LT(m.pelvis_rotation_deg, 70);
  EXPECT_GT(m.min_thigh_pitch_deg, 80);
  EXPECT_LT(m.min_chest_pitch_deg, -60);
  EXPECT_GT(m.head_forward_in, 15);
  EXPECT_GT(m.head_drop_in, 10);
  EXPECT_LT(r.energy_error, 0.01);
}

// How deep the skull is in a solid drawn as the half-space behind a face (through `origin`,
// facing the occupant along `normal`) that ends at `top` along `up` (the seat back's top edge):
// the largest depth of the skull's boundary, sampled at 7200 points from the written pose
// (segment centre and pitch) and the skull ellipse, independently of the model's contact
// geometry. A point's depth is the lesser of its distances to the face and to the top.
// Negative: the clearance of the nearest point.
double SkullInto(const RunResult& r, const SimulationConfig& c, std::size_t k,
                 const Eigen::Vector2d& origin, const Eigen::Vector2d& normal,
                 const Eigen::Vector2d& up, double top) {
  const std::size_t head = 3;
  EXPECT_EQ(r.segment_names[head], "head");
  const ContactEllipse& skull = c.occupant[head].ellipses[0];
  const double theta = r.pose_pitch[k][head];
  const Eigen::Vector2d centre =
      r.pose_position[k][head] +
      PitchMatrix(theta) * Eigen::Vector2d(skull.centre.x(), skull.centre.z());
  const Eigen::Matrix2d axes = PitchMatrix(theta + skull.pitch);
  double deepest = -1e9;
  for (int i = 0; i < 7200; ++i) {
    const double u = 2 * 3.14159265358979323846 * i / 7200;
    const Eigen::Vector2d p =
        centre + axes * Eigen::Vector2d(skull.a * std::cos(u), skull.c * std::sin(u));
    const double behind = (p - origin).dot(-normal), below = top - (p - origin).dot(up);
    deepest = std::max(deepest, std::min(behind, below));
  }
  return deepest;
}

// The first pose sample at or after the head strike (poses at every step).
std::size_t StrikeSample(const RunResult& r) {
  std::size_t k = 0;
  while (k + 1 < r.pose_times.size() && r.pose_times[k] < r.head_strike.time - 1e-9) ++k;
  return k;
}

// ... and where the geometry says: the seat ahead's back shell as tools/assetgen draws it (its
// rear face 3.2 in cushion + 0.8 in shell behind the cushion face, reclined 15 deg about the
// pan's rear edge at z = -15.2 in, 26 in high, shifted by the row pitch). The head comes over
// the top: it meets the top edge, which the model takes as sharp as drawn.
TEST(Simulation, HeadStrikeOnTheSeatAheadIsStable) {
  constexpr double kDeg = 3.14159265358979323846 / 180;
  SimulationConfig c = Far25Test2();  // seat row 35 in ahead by default
  c.output_interval = c.step;
  const RunResult r = Simulate(c);
  const Motion m = MotionOf(r);
  ASSERT_TRUE(r.head_strike.happened);
  EXPECT_EQ(r.head_strike.with, "seat_ahead");
  const Eigen::Vector2d face_normal(std::cos(15 * kDeg), -std::sin(15 * kDeg));  // fwd, up
  const Eigen::Vector2d origin =
      Eigen::Vector2d(c.row_pitch, -15.2 * kInch) - (3.2 + 0.8) * kInch * face_normal;
  const Eigen::Vector2d up(-std::sin(15 * kDeg), -std::cos(15 * kDeg));  // along the back
  const std::size_t k = StrikeSample(r);
  const double before = SkullInto(r, c, k - 1, origin, -face_normal, up, 26 * kInch);
  const double at = SkullInto(r, c, k, origin, -face_normal, up, 26 * kInch);
  std::printf("skull %.4f in into the seat-ahead shell before, %.4f in at the first contact\n",
              before / kInch, at / kInch);
  EXPECT_LT(before, 0);
  EXPECT_GE(at, 0);
  EXPECT_LT(at, 0.05 * kInch);
  // The human's lumbar column gives 2445 lb/in axially (the seed's discs): the upper body pulls
  // further out over the belt than on the pin it replaced, and the pelvis rolls 55 deg (41 on
  // the pin), still tens of degrees.
  EXPECT_LT(m.pelvis_rotation_deg, 60);
  EXPECT_LT(Peak(r, "head_ar", "g"), 300);
  EXPECT_LT(r.energy_error, 0.01);
}

// Settling ends at rest in the posture asked for: the torso, neck, head and arms at their
// requested pitches (they used to droop: the head 18 deg), the pelvis within a few degrees (it
// rolls back on the cushions), and then 200 ms more at 1 g move nothing.
TEST(Simulation, SettlesToRestInTheRequestedPosture) {
  constexpr double kDeg = 3.14159265358979323846 / 180;
  SimulationConfig c = Far25Test2();
  const PreparedRun run = Prepare(c);
  std::vector<Eigen::Vector2d> pos;
  std::vector<double> pitch;
  run.model.SledFramePlacement(0, run.q, &pos, &pitch);
  const auto& segments = run.model.segments();
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string& name = segments[i].name;
    const double error = (pitch[i] - c.posture.pitch.at(name)) / kDeg;
    std::printf("%-16s pitch %7.2f deg, asked %7.2f\n", name.c_str(), pitch[i] / kDeg,
                c.posture.pitch.at(name) / kDeg);
    const bool held = name == "upper_torso" || name == "neck" || name == "head" ||
                      name.find("arm") != std::string::npos;
    if (held) {
      EXPECT_LT(std::abs(error), 1.0) << name;
    }
    if (name == "lower_torso") {
      EXPECT_LT(std::abs(error), 4.0) << name;
    }
  }
  EXPECT_LT(run.model.KineticEnergy(run.q, run.qd), 1e-3);  // J
  // 200 ms more on the still sled.
  ModelOptions o = run.model.options();
  o.sled = SledMotion{};
  OccupantModel still(segments, run.model.environment(), o);
  still.SetNeutral(run.model.neutral());
  still.SetHold(run.model.hold());
  IntegratorState s;
  s.q = run.q;
  s.qd = run.qd;
  for (int k = 0; k < 2000; ++k) StepRk4(still, c.step, &s);
  std::vector<Eigen::Vector2d> pos2;
  std::vector<double> pitch2;
  still.SledFramePlacement(0, s.q, &pos2, &pitch2);
  for (std::size_t i = 0; i < segments.size(); ++i) {
    EXPECT_LT((pos2[i] - pos[i]).norm(), 2e-3) << segments[i].name;  // m
    EXPECT_LT(std::abs(pitch2[i] - pitch[i]) / kDeg, 0.5) << segments[i].name;
  }
}

// The seed's bulkhead case (1993 report): 35 in ahead, 16.9 g triangle over 160 ms at 44 ft/s,
// lap belt, F = A (e^{B d} - 1) + C d' with A = 720 lb, B = 0.71 /in, C0 = 1 lb s/in. The head
// strikes the bulkhead, before it meets the knees, where the geometry says: at the first
// contact the skull's forward extreme (computed here from the written pose, not by the
// model's support point) is on the bulkhead plane.
TEST(Simulation, SeedBulkheadCaseStrikesTheBulkhead) {
  SimulationConfig c;
  c.sled.pulse = Pulse::Triangle(16.9 * kStandardGravity, 0.080, 0.160);
  c.sled.initial_speed = 44 * 12 * kInch;
  c.front = FrontKind::kBulkhead;
  c.row_pitch = 35 * kInch;
  c.front_contact.law.kind = ForceLaw::Kind::kExponential;
  c.front_contact.law.A = 720 * kPoundForce;
  c.front_contact.law.B = 0.71 / kInch;
  c.front_contact.damping.hysteresis = 0;
  c.front_contact.damping.viscous = 1.0 * kPoundForce / kInch;
  c.output_interval = c.step;  // poses at every step, to find the instant of contact
  const RunResult r = Simulate(c);
  ASSERT_TRUE(r.head_strike.happened);
  EXPECT_EQ(r.head_strike.with, "bulkhead");
  if (r.head_knee.happened) {
    EXPECT_LT(r.head_strike.time, r.head_knee.time);
  }
  std::printf("bulkhead strike at %.4f s, %.1f ft/s\n", r.head_strike.time,
              r.head_strike.speed / (12 * kInch));
  EXPECT_GT(r.head_strike.speed / (12 * kInch), 30);
  const Eigen::Vector2d origin(c.row_pitch, 0), normal(-1, 0);  // the face, facing aft
  const std::size_t k = StrikeSample(r);
  const Eigen::Vector2d up(0, -1);  // the panel is 48 in tall
  const double before = SkullInto(r, c, k - 1, origin, normal, up, 48 * kInch);
  const double at = SkullInto(r, c, k, origin, normal, up, 48 * kInch);
  std::printf("skull %.4f in into the bulkhead before, %.4f in at the first contact\n",
              before / kInch, at / kInch);
  EXPECT_LT(before, 0);
  EXPECT_GE(at, 0);
  EXPECT_LT(at, 0.05 * kInch);  // one step at 13 m/s: 1.3 mm
}

// The point and direction the bulkhead's law used, as the run records them (channels
// bulkhead_head_skull_px, _pz, _fx, _fz): at every pose sample in contact the point lies on
// the skull's contact ellipse (from the written pose), where the ellipse's outward normal is
// opposite to the force, its depth behind the bulkhead face is the recorded deflection, and the
// force is the face's normal (aft) times the recorded normal force; the recorded dent's ends
// are where the ellipse's part behind the face begins and ends along it.
TEST(Simulation, ContactPointAndDirectionAreTheLaws) {
  SimulationConfig c;
  c.sled.pulse = Pulse::Triangle(16.9 * kStandardGravity, 0.080, 0.160);
  c.sled.initial_speed = 44 * 12 * kInch;
  c.front = FrontKind::kBulkhead;
  c.row_pitch = 35 * kInch;
  c.front_contact.law.kind = ForceLaw::Kind::kExponential;
  c.front_contact.law.A = 720 * kPoundForce;
  c.front_contact.law.B = 0.71 / kInch;
  c.front_contact.damping.viscous = 1.0 * kPoundForce / kInch;
  const RunResult r = Simulate(c);
  const std::string base = "bulkhead_head_skull";
  const Channel *force = r.Find(base + "_force"), *depth = r.Find(base + "_deflection");
  const Channel *px = r.Find(base + "_px"), *pz = r.Find(base + "_pz");
  const Channel *fx = r.Find(base + "_fx"), *fz = r.Find(base + "_fz");
  const Channel *lo_end = r.Find(base + "_dent_lo"), *hi_end = r.Find(base + "_dent_hi");
  ASSERT_TRUE(force && depth && px && pz && fx && fz && lo_end && hi_end);
  EXPECT_EQ(px->quantity, Quantity::kLength);
  EXPECT_EQ(fx->quantity, Quantity::kForce);
  // Contacts that never touched carry no point (the bulkhead's arms: none of them reach it).
  for (const Channel& ch : r.channels)
    if (ch.name.size() > 3 && ch.name.compare(ch.name.size() - 3, 3, "_px") == 0) {
      const Channel* f = r.Find(ch.name.substr(0, ch.name.size() - 3) + "_force");
      ASSERT_NE(f, nullptr) << ch.name;
      EXPECT_GT(*std::max_element(f->values.begin(), f->values.end()), 0) << ch.name;
    }
  const std::size_t head = 3;
  ASSERT_EQ(r.segment_names[head], "head");
  const ContactEllipse& skull = c.occupant[head].ellipses[0];
  int checked = 0;
  for (std::size_t k = 0; k < r.pose_times.size(); ++k) {
    const std::size_t j = static_cast<std::size_t>(std::lround(r.pose_times[k] / 1e-4));
    ASSERT_NEAR(r.channel_time->times[j], r.pose_times[k], 1e-9);
    if (!(force->values[j] > 0)) continue;
    ++checked;
    const double theta = r.pose_pitch[k][head];
    const Eigen::Vector2d centre =
        r.pose_position[k][head] +
        PitchMatrix(theta) * Eigen::Vector2d(skull.centre.x(), skull.centre.z());
    const Eigen::Matrix2d axes = PitchMatrix(theta + skull.pitch);
    const Eigen::Vector2d p(px->values[j], pz->values[j]), f(fx->values[j], fz->values[j]);
    const Eigen::Vector2d local = axes.transpose() * (p - centre);
    const double on = std::pow(local.x() / skull.a, 2) + std::pow(local.y() / skull.c, 2);
    EXPECT_NEAR(on, 1, 1e-6) << r.pose_times[k];
    // The ellipse's outward normal there (the gradient of its equation) and the force.
    const Eigen::Vector2d outward =
        (axes * Eigen::Vector2d(local.x() / (skull.a * skull.a), local.y() / (skull.c * skull.c)))
            .normalized();
    EXPECT_NEAR(f.norm(), force->values[j], 1e-9 * force->values[j]) << r.pose_times[k];
    EXPECT_NEAR((outward + f.normalized()).norm(), 0, 1e-6) << r.pose_times[k];
    EXPECT_NEAR((f.normalized() - Eigen::Vector2d(-1, 0)).norm(), 0, 1e-9) << r.pose_times[k];
    EXPECT_NEAR(p.x() - c.row_pitch, depth->values[j], 1e-9) << r.pose_times[k];
    // The dent: the extent along the face (z) of the ellipse's part behind the face plane
    // x = row pitch, from 20000 points of its boundary (all within the bulkhead's 48 in).
    double lo = 1e9, hi = -1e9;
    for (int s = 0; s < 20000; ++s) {
      const double u = 2 * 3.14159265358979323846 * s / 20000;
      const Eigen::Vector2d q =
          centre + axes * Eigen::Vector2d(skull.a * std::cos(u), skull.c * std::sin(u));
      if (q.x() >= c.row_pitch) lo = std::min(lo, q.y()), hi = std::max(hi, q.y());
    }
    // Along (-fz, fx) = (0, -1) from the point: z decreasing.
    EXPECT_NEAR(lo_end->values[j], p.y() - hi, 1e-4) << r.pose_times[k];
    EXPECT_NEAR(hi_end->values[j], p.y() - lo, 1e-4) << r.pose_times[k];
  }
  std::printf("%d pose samples in contact checked\n", checked);
  EXPECT_GT(checked, 5);
}

// A dent ends where the struck face does: the shank reaching under the seat ahead (its back's
// rear face runs 4.5 in below the seat's pivot, no further) is dented only along that face,
// though its long ellipse crosses the face's line far beyond it.
TEST(Simulation, ADentStaysOnItsFace) {
  SimulationConfig c = Far25Test2();
  c.front = FrontKind::kSeatBack;
  c.row_pitch = 35 * kInch;
  const RunResult r = Simulate(c);
  // The face as the simulation builds it (simulation.cpp: the seat ahead's pivot 35 in ahead of
  // this seat's at (0, -15.2) in, its back's rear face 4 in behind it, pitched 105 deg).
  const auto dir = [](double deg) -> Eigen::Vector2d {
    return PitchMatrix(deg * kDegToRad) * Eigen::Vector2d::UnitX();
  };
  const Eigen::Vector2d origin = Eigen::Vector2d(35, -15.2) * kInch + dir(15) * (-4.0 * kInch),
                        tangent = dir(105);
  const double s_min = -4.5 * kInch, s_max = 26 * kInch;
  int at_end = 0, checked = 0;
  for (const char* side : {"right", "left"}) {
    const std::string base = std::string("seat_ahead_") + side + "_lower_leg_shank";
    const Channel *force = r.Find(base + "_force"), *depth = r.Find(base + "_deflection");
    const Channel *px = r.Find(base + "_px"), *pz = r.Find(base + "_pz");
    const Channel *fx = r.Find(base + "_fx"), *fz = r.Find(base + "_fz");
    const Channel *lo = r.Find(base + "_dent_lo"), *hi = r.Find(base + "_dent_hi");
    ASSERT_TRUE(force && depth && px && pz && fx && fz && lo && hi) << base;
    for (std::size_t j = 0; j < force->values.size(); ++j) {
      if (!(force->values[j] > 0)) continue;
      ++checked;
      const Eigen::Vector2d push = Eigen::Vector2d(fx->values[j], fz->values[j]).normalized();
      const Eigen::Vector2d slide(-push.y(), push.x());
      const Eigen::Vector2d base_point =
          Eigen::Vector2d(px->values[j], pz->values[j]) + depth->values[j] * push;
      EXPECT_LE(lo->values[j], 0);
      EXPECT_GE(hi->values[j], 0);
      for (const double s : {lo->values[j], hi->values[j]}) {
        const double on = (base_point + s * slide - origin).dot(tangent);
        EXPECT_GE(on, s_min - 1e-6) << base << " at " << r.channel_time->times[j];
        EXPECT_LE(on, s_max + 1e-6) << base << " at " << r.channel_time->times[j];
        at_end += std::abs(on - s_min) < 1e-6;  // a micron
      }
    }
  }
  std::printf("%d samples in contact, %d dent ends at the face's lower end\n", checked, at_end);
  EXPECT_GT(checked, 50);
  EXPECT_GT(at_end, 10) << "the shank's ellipse runs past the face's end";
}

// On a stroking seat the belts ride the bucket: moving the bucket down its stroke and the
// occupant with it, rigidly, changes no belt's elongation and no pan contact (anchored to the
// sled, the lap belt and the torso strap would stretch by the stroke's projection on them).
TEST(Simulation, BeltsOnAStrokingSeatRideTheBucket) {
  SimulationConfig c = Far25Test2();
  c.restraint = Restraint::kLapShoulder;
  c.absorber.enabled = true;
  c.absorber.stroke = {0};
  c.absorber.force = {10000};
  c.absorber.stroke_limit = 0.3;
  c.absorber.mass = 18;
  c.absorber.centre = Eigen::Vector2d(9, -14) * kInch;
  const Environment env = BuildEnvironment(c, c.occupant);
  ASSERT_EQ(env.bodies.size(), 1u);
  ASSERT_EQ(env.belts.size(), 2u);
  OccupantModel model(c.occupant, env, ModelOptions{});
  const VectorQ q = PostureCoordinates(c.posture, c.occupant);
  model.FitBelts(q, -1 * kInch);  // both straps stretched an inch at rest
  const double stroke = 3 * kInch;
  VectorQ moved = q;
  moved[kStructureBase] = stroke;
  moved.head<2>() += stroke * c.absorber.direction;  // the lower torso's centre, (x, z)
  Evaluation at_rest, stroked, left_behind;
  model.Evaluate(0, q, VectorQ::Zero(), &at_rest);
  model.Evaluate(0, moved, VectorQ::Zero(), &stroked);
  for (std::size_t i = 0; i < env.belts.size(); ++i) {
    EXPECT_NEAR(at_rest.belt_elongation[i], 1 * kInch, 1e-9) << env.belts[i].name;
    EXPECT_NEAR(stroked.belt_elongation[i], 1 * kInch, 1e-9) << env.belts[i].name;
  }
  // The occupant moved alone, the bucket left where it was: the lap belt, below and behind the
  // pelvis, goes slack; the torso strap, above and behind the shoulders, stretches.
  moved[kStructureBase] = 0;
  model.Evaluate(0, moved, VectorQ::Zero(), &left_behind);
  EXPECT_EQ(left_behind.belt_elongation[0], 0) << env.belts[0].name;
  EXPECT_GT(left_behind.belt_elongation[1], 2 * kInch) << env.belts[1].name;
}

// The seat pan as a table: one point is the linear law it samples, and the run is the
// polynomial law's run; a stiffening three-point table (kinks in the force) keeps the energy
// balance as tight as the smooth laws do (its potential is the table's exact area).
TEST(Simulation, ATablePanRunsAsItsLawAndBalancesEnergy) {
  SimulationConfig poly = Far25Test2();
  poly.pan.law = ForceLaw{};
  poly.pan.law.k1 = 160 * kPoundForce / kInch;
  SimulationConfig table = poly;
  table.pan.law.kind = ForceLaw::Kind::kTable;
  table.pan.law.table_x = {1 * kInch};
  table.pan.law.table_f = {160 * kPoundForce};
  const RunResult a = Simulate(poly), b = Simulate(table);
  for (const char* channel : {"lumbar_compression", "lap_belt", "head_ar"}) {
    const char* unit = std::string(channel) == "head_ar" ? "g" : "lb";
    EXPECT_NEAR(Peak(b, channel, unit), Peak(a, channel, unit), 1e-6 * Peak(a, channel, unit))
        << channel;
  }
  SimulationConfig kinked = Far25Test2();
  kinked.pan.law = ForceLaw{};
  kinked.pan.law.kind = ForceLaw::Kind::kTable;
  kinked.pan.law.table_x = {0.5 * kInch, 1.5 * kInch, 2.5 * kInch};
  kinked.pan.law.table_f = {60 * kPoundForce, 400 * kPoundForce, 2000 * kPoundForce};
  const RunResult k = Simulate(kinked);
  std::printf("table pan: energy residual %.2e of the peak kinetic energy (polynomial %.2e)\n",
              k.energy_error, a.energy_error);
  EXPECT_EQ(k.diverged_at, -1);
  EXPECT_LT(k.energy_error, 1e-4);
  const double deepest = Peak(k, "pan_lower_torso_pelvis_deflection", "in");
  std::printf("the pelvis %.2f in into the pan\n", deepest);
  EXPECT_GT(deepest, 0.5) << "past the first kink";
}

// A step far too coarse for a stiff cushion: the state stops being finite, the run says when
// and stops there (the command refuses to write such a run).
TEST(Simulation, ANonFiniteStateIsReportedNotWritten) {
  SimulationConfig c = Far25Test2();
  c.step = 1e-3;
  c.pan.law.k1 = 1e11;  // N/m: ωh ≈ 86 at 1 ms
  const RunResult r = Simulate(c);
  EXPECT_EQ(r.diverged_at, 0);  // already while settling
  EXPECT_TRUE(r.pose_times.empty());
  c.pan.law.k1 = 3e8;  // unstable more slowly: finite, but the energy balance is far off
  const RunResult slow = Simulate(c);
  EXPECT_EQ(slow.diverged_at, -1);
  EXPECT_GT(slow.energy_error, 1.0);
}

}  // namespace
}  // namespace crashreel::dynamics
