#include "sim/injury/hic.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>
#include <random>
#include <vector>

#include "sim/injury/padding.hpp"
#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"
#include "tests/sim/injury/signals.hpp"

namespace crashreel::injury {
namespace {

using test::Sample;
using test::Sampled;
using test::W;

// The exhaustive O(N^2) search, written independently of the library: every pair of samples,
// integral by the trapezoid rule from scratch.
HicResult BruteForce(const Sampled& s, double window) {
  HicResult best;
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    double integral = 0;
    for (std::size_t j = i + 1; j < s.t.size(); ++j) {
      integral += 0.5 * (s.a[j] + s.a[j - 1]) * (s.t[j] - s.t[j - 1]);
      const double dt = s.t[j] - s.t[i];
      if (dt > window * (1 + 1e-9)) break;
      if (integral <= 0) continue;
      const double hic = dt * std::pow(integral / dt, 2.5);
      if (hic > best.hic) best = {hic, s.t[i], s.t[j], true};
    }
  }
  return best;
}

constexpr double kA = 80;     // g
constexpr double kT = 0.020;  // s

TEST(Hic, HalfSineUnlimited) {
  // HIC = 0.414646 A^2.5 T on a window of 0.670 T centred on the pulse.
  const Sampled s = Sample(0, kT, 2e-6, [](double t) { return kA * std::sin(kPi * t / kT); });
  const HicResult r = Hic(s.t, s.a, W(kUnlimitedWindow));
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.hic / (std::pow(kA, 2.5) * kT), 0.414646, 2e-6);
  EXPECT_NEAR((r.t2 - r.t1) / kT, 0.670, 5e-4);
  EXPECT_NEAR(0.5 * (r.t1 + r.t2), kT / 2, 1e-6);
}

TEST(Hic, HalfSineWindowLimited) {
  // A 15 ms window on a 40 ms half-sine (0.670 T = 26.8 ms): centred, full width, with
  // HIC = A^2.5 (2T/pi) x^-1.5 sin(x)^2.5, x = pi W / (2T).
  const double t_pulse = 0.040;
  const Sampled s =
      Sample(0, t_pulse, 1e-5, [&](double t) { return kA * std::sin(kPi * t / t_pulse); });
  const HicResult r = Hic(s.t, s.a, W(kHic15Window));
  const double x = kPi * kHic15Window / (2 * t_pulse);
  const double expected =
      std::pow(kA, 2.5) * (2 * t_pulse / kPi) * std::pow(x, -1.5) * std::pow(std::sin(x), 2.5);
  EXPECT_NEAR(r.hic / expected, 1, 5e-7);  // O((dt/T)^2) of the sampling
  EXPECT_NEAR(r.t1, 0.0125, 1e-9);
  EXPECT_NEAR(r.t2, 0.0275, 1e-9);
  EXPECT_NEAR(HalfSineHic(kA, t_pulse, kHic15Window) / expected, 1, 1e-14);
}

TEST(Hic, SymmetricTriangle) {
  // Unlimited: 0.246401 A^2.5 T on the centred 4T/7; limited to W < 4T/7: W A^2.5 (1 - W/2T)^2.5.
  const Sampled s =
      Sample(0, kT, 1e-6, [](double t) { return kA * (1 - std::abs(2 * t / kT - 1)); });
  const HicResult r = Hic(s.t, s.a, W(kUnlimitedWindow));
  EXPECT_NEAR(r.hic / (std::pow(kA, 2.5) * kT), 0.246401, 2e-6);
  EXPECT_NEAR((r.t2 - r.t1) / kT, 4.0 / 7, 1e-4);
  const double w = 0.005;
  const HicResult limited = Hic(s.t, s.a, W(w));
  EXPECT_NEAR(limited.hic / (w * std::pow(kA, 2.5) * std::pow(1 - w / (2 * kT), 2.5)), 1, 1e-9);
  EXPECT_NEAR(limited.t2 - limited.t1, w, 1e-9);
}

TEST(Hic, Square) {
  // A constant A over T: A^2.5 T unlimited (the whole pulse); A^2.5 W with a shorter window.
  const Sampled s = Sample(0, 0.020, 1e-4, [](double) { return kA; });
  const HicResult r = Hic(s.t, s.a, W(kUnlimitedWindow));
  EXPECT_NEAR(r.hic / (std::pow(kA, 2.5) * 0.020), 1, 1e-12);
  EXPECT_EQ(r.t1, 0);
  EXPECT_EQ(r.t2, s.t.back());
  const HicResult r15 = Hic(s.t, s.a, W(kHic15Window));
  EXPECT_NEAR(r15.hic / (std::pow(kA, 2.5) * 0.015), 1, 1e-9);
  EXPECT_NEAR(r15.t2 - r15.t1, 0.015, 1e-12);
}

TEST(Hic, PublishedSineExample) {
  // a = sin(20 pi t), 0 <= t <= 0.05 s at 0.1 ms, 30 ms window: 0.02048 on [0.010, 0.040].
  const Sampled s = Sample(0, 0.05, 1e-4, [](double t) { return std::sin(20 * kPi * t); });
  const HicResult r = Hic(s.t, s.a, W(0.030));
  EXPECT_NEAR(r.hic, 0.02048, 5e-6);
  EXPECT_NEAR(r.t1, 0.010, 1e-12);
  EXPECT_NEAR(r.t2, 0.040, 1e-12);
}

TEST(Hic, NegativeAndZeroSignalsHaveNoWindow) {
  const Sampled neg = Sample(0, 0.05, 1e-4, [](double t) { return -10 - t; });
  EXPECT_FALSE(Hic(neg.t, neg.a).found);
  EXPECT_EQ(Hic(neg.t, neg.a).hic, 0);
  const Sampled zero = Sample(0, 0.05, 1e-4, [](double) { return 0.0; });
  EXPECT_FALSE(Hic(zero.t, zero.a).found);
}

TEST(Hic, NegativeAverageWindowsSkipped) {
  // A positive pulse after a deep negative one: no window may straddle into the negative part.
  const Sampled s = Sample(0, 0.04, 1e-4, [](double t) {
    return t < 0.02 ? -200 * std::sin(kPi * t / 0.02) : 50 * std::sin(kPi * (t - 0.02) / 0.02);
  });
  const HicResult r = Hic(s.t, s.a, W(kUnlimitedWindow));
  EXPECT_GE(r.t1, 0.02);
  EXPECT_NEAR(r.hic, BruteForce(s, kUnlimitedWindow).hic, 1e-9 * r.hic);
}

TEST(Hic, RandomPulsesEqualBruteForce) {
  std::mt19937 rng(20240605);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 60; ++trial) {
    // A few overlapping bumps on noise, some negative, irregular sampling on some trials.
    const int n = 100 + static_cast<int>(u(rng) * 400);
    const bool irregular = trial % 3 == 0;
    Sampled s;
    double t = 0;
    struct Bump {
      double at, width, height;
    };
    std::vector<Bump> bumps;
    for (int b = 0; b < 4; ++b)
      bumps.push_back({u(rng) * 0.05, 0.002 + u(rng) * 0.02, -40 + u(rng) * 160});
    for (int k = 0; k < n; ++k) {
      double a = 10 * (u(rng) - 0.5);
      for (const Bump& b : bumps) a += b.height * std::exp(-std::pow((t - b.at) / b.width, 2));
      s.t.push_back(t);
      s.a.push_back(a);
      t += irregular ? 2e-5 + u(rng) * 2e-4 : 1e-4;
    }
    for (double window : {kHic15Window, kHic36Window, 0.0057, kUnlimitedWindow}) {
      const HicResult fast = Hic(s.t, s.a, W(window));
      const HicResult slow = BruteForce(s, window);
      SCOPED_TRACE(::testing::Message() << "trial " << trial << " window " << window);
      ASSERT_EQ(fast.found, slow.found);
      EXPECT_NEAR(fast.hic, slow.hic, 1e-10 * slow.hic);
      EXPECT_EQ(fast.t1, slow.t1);
      EXPECT_EQ(fast.t2, slow.t2);
    }
  }
}

TEST(Hic, IntervalClipsTheSearchWithInterpolatedEnds) {
  const Sampled s = Sample(0, 0.05, 1e-4, [](double t) { return std::sin(20 * kPi * t); });
  // Inside [0.02, 0.0355] the best unlimited window is the whole interval or part of it; the
  // interval ends between samples are window ends on the interpolated signal.
  HicOptions o = W(kUnlimitedWindow);
  o.from = 0.02005;
  o.to = 0.03555;
  const HicResult r = Hic(s.t, s.a, o);
  EXPECT_GE(r.t1, 0.02005);
  EXPECT_LE(r.t2, 0.03555);
  // Same as a brute force on the clipped samples with interpolated ends.
  Sampled c;
  auto lerp = [&](double at) {
    const auto k = static_cast<std::size_t>(at / 1e-4);
    return s.a[k] + (s.a[k + 1] - s.a[k]) * (at - s.t[k]) / 1e-4;
  };
  c.t.push_back(0.02005), c.a.push_back(lerp(0.02005));
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (s.t[k] > 0.02005 && s.t[k] < 0.03555) c.t.push_back(s.t[k]), c.a.push_back(s.a[k]);
  c.t.push_back(0.03555), c.a.push_back(lerp(0.03555));
  EXPECT_NEAR(r.hic, BruteForce(c, kUnlimitedWindow).hic, 1e-12);
}

TEST(Hic, IntervalOutsideTheRecordIsAnError) {
  const Sampled s = Sample(0, 0.05, 1e-4, [](double) { return 1.0; });
  EXPECT_THROW(Hic(s.t, s.a, W(kHic36Window, 0.04, 0.06)), Error);
  EXPECT_THROW(Hic(s.t, s.a, W(kHic36Window, 0.03, 0.02)), Error);
}

TEST(Hic, HicOfWindowMatches) {
  const Sampled s = Sample(0, 0.05, 1e-4, [](double t) { return std::sin(20 * kPi * t); });
  EXPECT_NEAR(HicOfWindow(s.t, s.a, 100, 400), Hic(s.t, s.a, W(0.030)).hic, 1e-15);
}

}  // namespace
}  // namespace crashreel::injury
