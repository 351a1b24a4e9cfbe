#include "sim/injury/criteria.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"
#include "tests/sim/injury/signals.hpp"

namespace crashreel::injury {
namespace {

using test::Sample;
using test::Sampled;

TEST(SeverityIndex, HalfSine) {
  // SI = A^2.5 T Gamma(1.75) / (sqrt(pi) Gamma(2.25)) = 0.457656 A^2.5 T.
  const double A = 60, T = 0.010;
  const Sampled s = Sample(0, T, 1e-6, [&](double t) { return A * std::sin(kPi * t / T); });
  EXPECT_NEAR(SeverityIndex(s.t, s.a) / (std::pow(A, 2.5) * T), 0.457656, 1e-6);
}

TEST(SeverityIndex, ExactOnLinearPieces) {
  // A ramp from 0 to A over T: A^2.5 T / 3.5 exactly, on two samples; a constant: A^2.5 T.
  EXPECT_NEAR(SeverityIndex(std::vector{0.0, 0.01}, std::vector{0.0, 40.0}),
              std::pow(40, 2.5) * 0.01 / 3.5, 1e-12);
  EXPECT_NEAR(SeverityIndex(std::vector{0.0, 0.01}, std::vector{40.0, 40.0}),
              std::pow(40, 2.5) * 0.01, 1e-12);
  // Nearly constant pieces go through the series; it agrees with the closed form.
  const double lo = 40, hi = 40 * (1 + 1e-4);
  EXPECT_NEAR(SeverityIndex(std::vector{0.0, 1.0}, std::vector{lo, hi}),
              (std::pow(hi, 3.5) - std::pow(lo, 3.5)) / (3.5 * (hi - lo)), 1e-9);
  // A piece crossing zero counts its positive part only: -A..A over 2T is the ramp 0..A over T.
  EXPECT_NEAR(SeverityIndex(std::vector{0.0, 0.02}, std::vector{-40.0, 40.0}),
              std::pow(40, 2.5) * 0.01 / 3.5, 1e-12);
}

TEST(Clip, HalfSineBothDefinitions) {
  // A unimodal pulse: both definitions give A cos(pi D / (2 T)) for D = 3 ms.
  const double A = 50, T = 0.080;
  const Sampled s = Sample(0, T, 1e-4, [&](double t) { return A * std::sin(kPi * t / T); });
  const double expected = A * std::cos(kPi * 0.003 / (2 * T));
  EXPECT_NEAR(ClipCumulative(s.t, s.a), expected, 1e-4);
  EXPECT_NEAR(ClipContinuous(s.t, s.a), expected, 1e-4);
}

TEST(Clip, TriangleIsExact) {
  // Symmetric triangle, peak A at T/2: A (1 - D / T) for either definition, exact on samples.
  const double A = 40, T = 0.1;
  const Sampled s = Sample(0, T, 1e-3, [&](double t) { return A * (1 - std::abs(2 * t / T - 1)); });
  EXPECT_NEAR(ClipCumulative(s.t, s.a), A * (1 - 0.003 / T), 1e-10);
  EXPECT_NEAR(ClipContinuous(s.t, s.a), A * (1 - 0.003 / T), 1e-10);
}

TEST(Clip, DefinitionsDifferOnTwoSpikes) {
  // Two 2 ms plateaus at 30 g separated by 10 g: 3 ms cumulative above 30 g... the cumulative
  // clip is 30 g (4 ms in total), the continuous one is lower (no single 3 ms at 30 g).
  const std::vector<double> t = {0, 0.001, 0.003, 0.004, 0.010, 0.011, 0.013, 0.014};
  const std::vector<double> a = {0, 30, 30, 10, 10, 30, 30, 0};
  EXPECT_NEAR(ClipCumulative(t, a), 30, 1e-12);
  // Best single window: [0.0005.., ...] the ramp/plateau/ramp of the first spike; the window
  // minimum is where the two ends are level: start s on 0..30 rising (30 (s - 0) / 0.001), end
  // s + 0.003 on 30..10 falling (30 - 20 (e - 0.003) / 0.001) -> 30000 s = 30 - 20000 s.
  const double s = 30.0 / 50000;
  EXPECT_NEAR(ClipContinuous(t, a), 30000 * s, 1e-9);
  EXPECT_LT(ClipContinuous(t, a), ClipCumulative(t, a));
}

TEST(Clip, SquareAndFlatTop) {
  const std::vector<double> t = {0, 0.001, 0.005, 0.006};
  const std::vector<double> a = {0, 20, 20, 0};
  EXPECT_DOUBLE_EQ(ClipCumulative(t, a), 20);
  EXPECT_DOUBLE_EQ(ClipContinuous(t, a), 20);
}

TEST(Clip, ContinuousEqualsDenseSearch) {
  // Against a dense scan of window starts with the minimum on a fine grid.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5, 40);
  Sampled s;
  for (int k = 0; k < 60; ++k) s.t.push_back(k * 2.5e-4), s.a.push_back(u(rng));
  auto at = [&](double x) {
    std::size_t k = 1;
    while (k + 1 < s.t.size() && s.t[k] < x) ++k;
    return s.a[k - 1] + (s.a[k] - s.a[k - 1]) * (x - s.t[k - 1]) / (s.t[k] - s.t[k - 1]);
  };
  double dense = -1e9;
  for (double x = 0; x + 0.003 <= s.t.back(); x += 1e-6) {
    double m = std::min(at(x), at(x + 0.003));
    for (std::size_t k = 0; k < s.t.size(); ++k)
      if (s.t[k] > x && s.t[k] < x + 0.003) m = std::min(m, s.a[k]);
    dense = std::max(dense, m);
  }
  const double exact = ClipContinuous(s.t, s.a);
  EXPECT_GE(exact, dense - 1e-12);
  EXPECT_NEAR(exact, dense, 0.1);  // the grid step 1 us times slopes up to ~1e5 g/s
}

TEST(Clip, ShortRecordIsAnError) {
  EXPECT_THROW(ClipCumulative(std::vector{0.0, 0.002}, std::vector{1.0, 1.0}), Error);
  EXPECT_THROW(ClipContinuous(std::vector{0.0, 0.002}, std::vector{1.0, 1.0}), Error);
}

TEST(Dri, StepIsOnePlusOvershoot) {
  // Step of a0 g: x_max = (1 + exp(-zeta pi / sqrt(1 - zeta^2))) a0 / w^2 -> DRI 1.486 a0,
  // at the first peak pi / w_d, found inside a sample interval.
  const double a0 = 12;
  const Sampled s = Sample(0, 0.3, 1e-3, [&](double) { return a0; });
  const DriResult r = Dri(s.t, s.a);
  const double overshoot = std::exp(-kDriZeta * kPi / std::sqrt(1 - kDriZeta * kDriZeta));
  EXPECT_NEAR(r.dri, (1 + overshoot) * a0, 1e-9);
  EXPECT_NEAR(r.dri / a0, 1.486, 5e-4);
  EXPECT_NEAR(r.time, kPi / (kDriOmega * std::sqrt(1 - kDriZeta * kDriZeta)), 1e-9);
}

TEST(Dri, ExactForRampsAtAnySampling) {
  // A ramp to a hold (piecewise linear): two samplings of the same piecewise-linear input agree.
  auto f = [](double t) { return t < 0.02 ? 800 * t : 16.0; };
  const Sampled fine = Sample(0, 0.2, 1e-5, f);
  const Sampled coarse = Sample(0, 0.2, 1e-2, f);
  EXPECT_NEAR(Dri(fine.t, fine.a).dri, Dri(coarse.t, coarse.a).dri, 1e-9);
}

}  // namespace
}  // namespace crashreel::injury
