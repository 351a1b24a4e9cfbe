#include "sim/injury/padding.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "sim/injury/far.hpp"
#include "sim/injury/hic.hpp"
#include "sim/kinematics/units.hpp"
#include "tests/sim/injury/signals.hpp"

namespace crashreel::injury {
namespace {

using test::W;

constexpr double kMass = 4.5;         // kg, a head
constexpr double kStiffness = 2.0e5;  // N/m
constexpr double kSpeed = 8.0;        // m/s

TEST(Padding, HalfSineResponseOfALinearSpring) {
  const PaddingImpact r = PaddingResponse(kMass, kStiffness, kSpeed);
  const double w = std::sqrt(kStiffness / kMass);
  EXPECT_DOUBLE_EQ(r.duration, kPi / w);
  EXPECT_DOUBLE_EQ(r.max_crush, kSpeed / w);
  EXPECT_DOUBLE_EQ(r.peak_g, kSpeed * w / kStandardGravity);
  EXPECT_NEAR(r.hic / (std::pow(r.peak_g, 2.5) * r.duration), 0.414646, 1e-6);
}

TEST(Padding, ResponseMatchesIntegratedMotion) {
  // Integrate m x'' = -k x from x' = v by small steps; the deceleration history's HIC (search
  // on samples) and peaks match the closed forms.
  const double w = std::sqrt(kStiffness / kMass), dt = 1e-6;
  std::vector<double> t, a;
  double x = 0, v = kSpeed, time = 0;
  double x_max = 0;
  while (x >= 0) {
    t.push_back(time);
    a.push_back(kStiffness * x / kMass / kStandardGravity);
    // Exact rotation of the oscillator's phase (no integration error).
    const double c = std::cos(w * dt), s = std::sin(w * dt);
    const double x1 = x * c + v / w * s, v1 = -x * w * s + v * c;
    x = x1, v = v1, time += dt;
    x_max = std::max(x_max, x);
  }
  const PaddingImpact r = PaddingResponse(kMass, kStiffness, kSpeed);
  EXPECT_NEAR(time, r.duration, 2 * dt);
  EXPECT_NEAR(x_max, r.max_crush, 1e-9);
  EXPECT_NEAR(Hic(t, a, W(kUnlimitedWindow)).hic / r.hic, 1, 1e-4);
  const PaddingImpact r36 = PaddingResponse(kMass, kStiffness, kSpeed, kHic36Window);
  EXPECT_NEAR(Hic(t, a, W(kHic36Window)).hic / r36.hic, 1, 1e-4);
}

TEST(Padding, AllowableStiffnessGivesTheLimit) {
  for (double speed : {4.0, 8.0, 13.4}) {
    const double k = AllowableStiffness(kMass, speed, 1000);
    EXPECT_NEAR(PaddingResponse(kMass, k, speed).hic, 1000, 1e-7);
    // HIC grows as k^0.75 (w^1.5): twice the stiffness, 2^0.75 the HIC.
    EXPECT_NEAR(PaddingResponse(kMass, 2 * k, speed).hic, 1000 * std::pow(2, 0.75), 1e-6);
    // A window that binds lowers HIC, so more stiffness is allowed.
    const double k15 = AllowableStiffness(kMass, speed, 1000, kHic15Window);
    EXPECT_GE(k15, k * (1 - 1e-12));
    EXPECT_NEAR(PaddingResponse(kMass, k15, speed, kHic15Window).hic, 1000, 1e-6);
  }
}

TEST(Padding, WindowBindsOnlyForLongPulses) {
  // Soft padding: duration pi sqrt(m/k) longer than 36 ms / 0.670, so HIC36 < HIC unlimited.
  const PaddingImpact soft = PaddingResponse(kMass, 1e3, kSpeed, kHic36Window);
  EXPECT_LT(soft.hic, PaddingResponse(kMass, 1e3, kSpeed).hic);
  EXPECT_DOUBLE_EQ(HalfSineHic(10, 0.02, kHic36Window), HalfSineHic(10, 0.02));
  EXPECT_NEAR(HalfSineHicWindowFraction(), 0.670230, 1e-6);
}

TEST(Padding, TableCheck) {
  const double k_allow = AllowableStiffness(kMass, kSpeed);
  const PaddingImpact at_allow = PaddingResponse(kMass, k_allow, kSpeed);
  const PaddingVerdict ok = CheckPadding({"soft", 0.5 * k_allow, 1.0}, kMass, kSpeed);
  EXPECT_TRUE(ok.pass);
  const PaddingVerdict stiff = CheckPadding({"stiff", 2 * k_allow, 1.0}, kMass, kSpeed);
  EXPECT_FALSE(stiff.hic_pass);
  EXPECT_FALSE(stiff.pass);
  const PaddingVerdict thin =
      CheckPadding({"thin", 0.5 * k_allow, 0.5 * at_allow.max_crush}, kMass, kSpeed);
  EXPECT_TRUE(thin.hic_pass);
  EXPECT_TRUE(thin.bottoms_out);
  EXPECT_FALSE(thin.pass);
}

TEST(Far, ChecksEachMeasureAgainstItsLimit) {
  FarMeasures m;
  m.hic = 1000;  // "must not exceed": the limit itself passes
  m.lumbar_compression_lb = 1600;
  m.strap_tension_lb = {1200, 1100};
  m.dual_strap_total_lb = 2100;
  m.femur_compression_lb = {900};
  const std::vector<FarCheck> c = FarChecks(m);
  ASSERT_EQ(c.size(), 6u);
  EXPECT_TRUE(c[0].pass);
  EXPECT_EQ(c[1].measure, "lumbar compression");
  EXPECT_FALSE(c[1].pass);
  EXPECT_EQ(c[1].limit, 1500);
  EXPECT_EQ(c[2].measure, "upper-torso strap 1");
  EXPECT_EQ(c[2].limit, 1750);
  EXPECT_TRUE(c[3].pass);
  EXPECT_EQ(c[4].limit, 2000);
  EXPECT_FALSE(c[4].pass);
  EXPECT_EQ(c[5].limit, 2250);
  EXPECT_TRUE(c[5].pass);
  EXPECT_TRUE(FarChecks({}).empty());
}

}  // namespace
}  // namespace crashreel::injury
