// The validation suite (ctest label `validation`): the published cases V1-V3 of
// /work/shared/reference/validation.md, run from the configs shipped in
// assets/runs/validation/, each figure against the target range of issue 13.
//
// What a test here asserts, per figure:
// - whether the figure is inside its target range, as the README's validation table says it is
//   ("met") or is not ("miss"): a miss is asserted as a miss, so that the table cannot go stale
//   in either direction (a model change that brings a figure into range, or out of it, fails
//   here until the README and this file say so);
// - that the figure is the one the README quotes, within 1 % (the table is this run's output);
// - that halving the integration step changes it by under 1 %.
// Nothing here is fitted: the configs' parameters are the dummy's and the seed's (or assumed,
// and said so in the configs); the figures are what the model gives.
//
// `ctest --test-dir build -L validation -V` prints every figure with its range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "io/sim_config.hpp"
#include "sim/dynamics/simulation.hpp"
#include "sim/injury/cfc.hpp"
#include "sim/injury/criteria.hpp"
#include "sim/injury/hic.hpp"
#include "sim/kinematics/units.hpp"
#include "tests/test_support.hpp"

namespace crashreel {
namespace {

using dynamics::RunResult;

// The runs, at the config's step and at half of it, each made once.
const RunResult& RunOf(const std::string& config, bool half_step) {
  static std::map<std::pair<std::string, bool>, RunResult> runs;
  const auto key = std::make_pair(config, half_step);
  auto it = runs.find(key);
  if (it == runs.end()) {
    dynamics::SimulationConfig c =
        ReadSimConfig(test::SourcePath("assets/runs/validation/" + config)).config;
    if (half_step) c.step /= 2;
    it = runs.emplace(key, dynamics::Simulate(c)).first;
  }
  return it->second;
}

std::vector<double> In(const RunResult& r, const char* name, const char* unit) {
  const Channel* c = r.Find(name);
  if (!c) throw std::runtime_error(std::string("the run has no channel ") + name);
  return c->In(unit);
}

double Max(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

// Figures of a run (the model's signals, unfiltered as `crashreel simulate` reports them, except
// DRI, computed as `crashreel criteria` does: the pelvis's upward acceleration at CFC 180).
double HeadPeakG(const RunResult& r) { return Max(In(r, "head_ar", "g")); }
double Hic36(const RunResult& r) {
  return injury::Hic(r.channel_time->times, In(r, "head_ar", "g")).hic;
}
double LumbarCompressionLb(const RunResult& r) { return Max(In(r, "lumbar_compression", "lb")); }
// The column's largest shortening (the deformation channel is its length change, shortening
// negative).
double LumbarShorteningIn(const RunResult& r) {
  std::vector<double> d = In(r, "lumbar_deformation", "in");
  for (double& v : d) v = -v;
  return Max(d);
}
double DriPelvis(const RunResult& r) {
  const std::vector<double>& t = r.channel_time->times;
  std::vector<double> up = injury::CfcFilter(In(r, "pelvis_az", "g"), t[1] - t[0], 180);
  for (double& v : up) v = -v;
  return injury::Dri(t, up).dri;
}

struct Figure {
  const char* name;    // test name
  const char* config;  // in assets/runs/validation/
  const char* quantity;
  std::function<double(const RunResult&)> measure;
  double low, high;  // the target range of issue 13 (inclusive)
  bool met;          // as the README's table says
  double reported;   // the figure the README's table quotes
};

// The README's validation table, figure by figure.
const std::vector<Figure>& Figures() {
  static const std::vector<Figure> kFigures = {
      {"V1_LumbarPeak", "v1-niar-far23-test1.yaml", "lumbar compression peak (lb)",
       LumbarCompressionLb, 1050, 1950, false, 2292.1},
      {"V1_Hic36", "v1-niar-far23-test1.yaml", "HIC36", Hic36, 49, 147, false, 32.0},
      {"V2_LumbarShortening", "v2-blackhawk-ea-seat.yaml", "lumbar axial deformation (in)",
       LumbarShorteningIn, 0.36, 0.68, false, 0.159},
      {"V2_LumbarPeak", "v2-blackhawk-ea-seat.yaml", "lumbar compression peak (lb)",
       LumbarCompressionLb, 1500, 1e9, false, 1190.9},
      {"V2_Dri", "v2-blackhawk-ea-seat.yaml", "DRI (pelvis, CFC 180)", DriPelvis, 15, 25, true,
       23.91},
      {"V3_Hic36", "v3-blackhawk-rigid-6g.yaml", "HIC36", Hic36, 68, 126, false, 46.17},
      {"V3_HeadPeak", "v3-blackhawk-rigid-6g.yaml", "head resultant peak (g)", HeadPeakG, 18, 32,
       true, 19.78},
  };
  return kFigures;
}

class Validation : public testing::TestWithParam<Figure> {};

TEST_P(Validation, FigureAsTheReadmeSays) {
  const Figure& f = GetParam();
  const double value = f.measure(RunOf(f.config, false));
  const double half = f.measure(RunOf(f.config, true));
  const bool inside = value >= f.low && value <= f.high;
  std::printf("validation %-20s %-32s %10.4g  target %g-%g  %s  (step halved: %.4g, %+.3f %%)\n",
              f.name, f.quantity, value, f.low, f.high, inside ? "met" : "MISS", half,
              (value - half) / half * 100);
  EXPECT_EQ(inside, f.met) << f.quantity << " " << value << ", target " << f.low << "-" << f.high
                           << ": the README's table says " << (f.met ? "met" : "miss");
  EXPECT_NEAR(value, f.reported, 0.01 * std::abs(f.reported))
      << f.quantity << ": the README's table quotes " << f.reported;
  EXPECT_LT(std::abs(value - half), 0.01 * std::abs(half))
      << f.quantity << " at the config's step " << value << ", at half of it " << half;
}

INSTANTIATE_TEST_SUITE_P(Cases, Validation, testing::ValuesIn(Figures()),
                         [](const testing::TestParamInfo<Figure>& i) { return i.param.name; });

// The validated runs are the dummy's.
TEST(ValidationConfigs, UseTheHybridIiDummy) {
  for (const char* config :
       {"v1-niar-far23-test1.yaml", "v2-blackhawk-ea-seat.yaml", "v3-blackhawk-rigid-6g.yaml"})
    EXPECT_EQ(RunOf(config, false).occupant, "hybrid2-50th") << config;
}

}  // namespace
}  // namespace crashreel
