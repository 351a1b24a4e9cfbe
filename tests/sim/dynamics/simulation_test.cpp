// Verification of the sled-occupant core (issue 6's list): energy, momentum, statics, a
// pendulum, a dropped ellipsoid, step halving, and the pulse as sled motion vs pseudo-force.
#include "sim/dynamics/simulation.hpp"

#include <gtest/gtest.h>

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

double Peak(const RunResult& r, const std::string& name) {
  const Channel* c = r.Find(name);
  EXPECT_NE(c, nullptr) << name;
  double p = 0;
  for (double v : c->values) p = std::max(p, std::abs(v));
  return p;
}

TEST(Simulation, Far25Test2Runs) {
  const RunResult r = Simulate(Far25Test2());
  const Channel* head = r.Find("head_ar_g");
  const HicResult hic = SimpleHic(r.channel_times, head->values, 0.036);
  std::printf(
      "peak head %.1f g, chest %.1f g, pelvis %.1f g, lap %.0f lb, lumbar %.0f lb, HIC36 %.0f "
      "(%.3f-%.3f), excursion %.1f in, strike %d %s at %.3f s %.1f ft/s, energy residual %.2e\n",
      Peak(r, "head_ar_g"), Peak(r, "chest_ar_g"), Peak(r, "pelvis_ar_g"), Peak(r, "lap_belt_lb"),
      Peak(r, "lumbar_compression_lb"), hic.value, hic.t1, hic.t2, r.head_excursion / kInch,
      r.head_strike.happened, r.head_strike.with.c_str(), r.head_strike.time,
      r.head_strike.speed / (12 * kInch), r.energy_error);
  EXPECT_GT(Peak(r, "lap_belt_lb"), 500);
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

TEST(Simulation, HeadStrikeOnTheSeatAheadIsStable) {
  const RunResult r = Simulate(Far25Test2());  // seat row 35 in ahead by default
  const Motion m = MotionOf(r);
  EXPECT_TRUE(r.head_strike.happened);
  EXPECT_EQ(r.head_strike.with, "seat_ahead");
  EXPECT_LT(m.pelvis_rotation_deg, 45);
  EXPECT_LT(Peak(r, "head_ar_g"), 300);
  EXPECT_LT(r.energy_error, 0.01);
}

}  // namespace
}  // namespace crashreel::dynamics
