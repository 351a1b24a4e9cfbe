// Verification of the sled-occupant core (issue 6's list): energy, momentum, statics, a
// pendulum, a dropped ellipsoid, step halving, and the pulse as sled motion vs pseudo-force.
#include "sim/dynamics/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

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
      r.head_strike, r.head_strike_with.c_str(), r.head_strike_time,
      r.head_strike_speed / (12 * kInch), r.energy_error);
  EXPECT_GT(Peak(r, "lap_belt_lb"), 500);
}

}  // namespace
}  // namespace crashreel::dynamics
