#include "sim/injury/cfc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel::injury {
namespace {

class CfcClass : public ::testing::TestWithParam<int> {};

TEST_P(CfcClass, ImpulseResponseSymmetricSummingToOne) {
  const double cfc = GetParam();
  const double dt = 1e-5;  // 100 kHz
  const std::size_t n = 40001, mid = n / 2;
  std::vector<double> x(n, 0.0);
  x[mid] = 1;
  const std::vector<double> y = CfcFilter(x, dt, cfc);
  const double sum = std::accumulate(y.begin(), y.end(), 0.0);
  EXPECT_NEAR(sum, 1, 1e-9);
  double asym = 0, peak = 0;
  for (std::size_t k = 1; k < mid; ++k) asym = std::max(asym, std::abs(y[mid - k] - y[mid + k]));
  for (double v : y) peak = std::max(peak, std::abs(v));
  EXPECT_LT(asym, 1e-12 * peak);
}

TEST_P(CfcClass, DcGainOne) {
  const std::vector<double> x(5000, 7.5);
  for (double v : CfcFilter(x, 1e-4, GetParam())) EXPECT_NEAR(v, 7.5, 1e-9);
}

TEST_P(CfcClass, MinusThreeDecibelsNear1667Cfc) {
  // At a high sample rate the forward-backward filter is -3 dB at 0.8023 of the design
  // frequency 2.0775 CFC, i.e. 1.667 CFC.
  const double cfc = GetParam(), dt = 1e-6;
  const double f = 1.667 * cfc;
  const std::size_t n = static_cast<std::size_t>(40 / (f * dt));  // 40 periods
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = std::sin(2 * kPi * f * static_cast<double>(k) * dt);
  const std::vector<double> y = CfcFilter(x, dt, cfc);
  // Amplitude over the middle periods (away from the ends).
  double amplitude = 0;
  for (std::size_t k = n / 4; k < 3 * n / 4; ++k) amplitude = std::max(amplitude, std::abs(y[k]));
  EXPECT_NEAR(20 * std::log10(amplitude), -3.0, 0.05);
}

INSTANTIATE_TEST_SUITE_P(J211, CfcClass, ::testing::Values(60, 180, 600, 1000));

TEST(Cfc, CoefficientsOfAppendixC) {
  // CFC 60 at 10 kHz, from the formulas of Appendix C by hand.
  const double wd = 2 * kPi * 60 * 2.0775, wa = std::tan(wd * 1e-4 / 2);
  const double d = 1 + std::sqrt(2.0) * wa + wa * wa;
  const CfcCoefficients c = CfcDesign(60, 1e-4);
  EXPECT_DOUBLE_EQ(c.a0, wa * wa / d);
  EXPECT_DOUBLE_EQ(c.a1, 2 * wa * wa / d);
  EXPECT_DOUBLE_EQ(c.b1, -2 * (wa * wa - 1) / d);
  EXPECT_DOUBLE_EQ(c.b2, (-1 + std::sqrt(2.0) * wa - wa * wa) / d);
  // ISO 6487's constant 1.25 * 5/3 gives a slightly higher design frequency.
  EXPECT_GT(CfcDesign(60, 1e-4, CfcConstant::kIso6487).a0, c.a0);
}

TEST(Cfc, PaddingRemovesTheStartTransient) {
  // A constant offset: with padding the output is the offset from the first sample; without it
  // (zero initial state) the first samples are far off.
  const std::vector<double> x(2000, 100.0);
  EXPECT_NEAR(CfcFilter(x, 1e-4, 180).front(), 100, 1e-9);
  double worst = 0;
  for (double v : CfcFilter(x, 1e-4, 180, {CfcConstant::kSaeJ211, CfcPadding::kNone}))
    worst = std::max(worst, std::abs(v - 100));
  EXPECT_GT(worst, 10);
}

TEST(Cfc, TooLowSampleRateIsAnError) { EXPECT_THROW(CfcDesign(1000, 1.0 / 3000), Error); }

TEST(Cfc, UniformInterval) {
  EXPECT_DOUBLE_EQ(UniformInterval(std::vector{0.0, 0.1, 0.2}, "CFC"), 0.1);
  EXPECT_THROW(UniformInterval(std::vector{0.0, 0.1, 0.3}, "CFC"), Error);
}

TEST(Cfc, Resultant) {
  const std::vector<double> x = {3, 0}, y = {4, 0}, z = {0, 2};
  const std::vector<std::span<const double>> c = {x, y, z};
  EXPECT_EQ(Resultant(c), (std::vector<double>{5, 2}));
}

}  // namespace
}  // namespace crashreel::injury
