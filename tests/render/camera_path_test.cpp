#include "render/camera_path.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace crashreel::render {
namespace {

Eigen::VectorXd V(double a) { return Eigen::VectorXd::Constant(1, a); }

TEST(C1Curve, PassesThroughKeysAndHoldsOutside) {
  const C1Curve c({0.0, 0.1, 0.35, 0.4}, {V(1), V(3), V(-2), V(0.5)});
  EXPECT_DOUBLE_EQ(c.At(0.0)[0], 1);
  EXPECT_DOUBLE_EQ(c.At(0.1)[0], 3);
  EXPECT_DOUBLE_EQ(c.At(0.35)[0], -2);
  EXPECT_DOUBLE_EQ(c.At(0.4)[0], 0.5);
  EXPECT_DOUBLE_EQ(c.At(-1)[0], 1);
  EXPECT_DOUBLE_EQ(c.At(9)[0], 0.5);
  EXPECT_EQ(c.Velocity(-1)[0], 0);
  EXPECT_EQ(c.Velocity(9)[0], 0);
}

TEST(C1Curve, VelocityIsContinuousAtEveryKey) {
  // Uneven key spacing, values going up and down.
  const std::vector<double> t = {0.0, 0.1, 0.35, 0.4, 1.0};
  const C1Curve c(t, {V(1), V(3), V(-2), V(0.5), V(4)});
  const double h = 1e-7;
  for (double tk : t) {
    // One-sided difference quotients of the value on each side agree with each other and
    // with Velocity(): no kink at the key (zero at the end keys, where the value is held).
    const double left = (c.At(tk)[0] - c.At(tk - h)[0]) / h;
    const double right = (c.At(tk + h)[0] - c.At(tk)[0]) / h;
    EXPECT_NEAR(left, right, 1e-4 * (1 + std::abs(left))) << "at t = " << tk;
    EXPECT_NEAR(c.Velocity(tk + 1e-12)[0], right, 1e-3 * (1 + std::abs(right))) << tk;
  }
  EXPECT_NEAR(c.Velocity(0.0)[0], 0, 1e-12);
  EXPECT_NEAR((c.At(1.0)[0] - c.At(1.0 - h)[0]) / h, 0, 1e-5);
}

TEST(C1Curve, VelocityMatchesDifferencesInsideSegments) {
  const C1Curve c({0.0, 0.2, 0.5}, {V(0), V(1), V(0)});
  for (double t : {0.05, 0.15, 0.3, 0.45}) {
    const double h = 1e-6;
    EXPECT_NEAR(c.Velocity(t)[0], (c.At(t + h)[0] - c.At(t - h)[0]) / (2 * h), 1e-5);
  }
}

TEST(C1Curve, InteriorTangentIsTheThreePointSlope) {
  // For samples of a quadratic the interior tangent is its exact derivative, even with uneven
  // keys: f = t^2 at 0, 1, 3 has f'(1) = 2.
  const C1Curve c({0.0, 1.0, 3.0}, {V(0), V(1), V(9)});
  EXPECT_NEAR(c.Velocity(1.0 + 1e-12)[0], 2.0, 1e-9);
}

std::vector<Eigen::Vector3d> UnitCube() {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 8; ++i)
    p.emplace_back(i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.5 : -0.5);
  return p;
}

TEST(CameraPath, AzimuthGoesTheShortWayRound) {
  CameraKey a, b;
  a.t = 0, a.azimuth_deg = 170;
  b.t = 1, b.azimuth_deg = -170;
  const CameraPath path({a, b}, {}, UnitCube(), 1.0);
  // Halfway the eye is at azimuth 180 (-x), not 0 (+x).
  const Camera c = path.At(0.5);
  const Eigen::Vector3d to_eye = (c.eye - c.target).normalized();
  EXPECT_NEAR(to_eye.x(), -1, 1e-9);
  EXPECT_NEAR(to_eye.y(), 0, 1e-9);
}

TEST(CameraPath, EyeMovesWithContinuousVelocity) {
  std::vector<CameraKey> keys(3);
  keys[0].t = 0, keys[0].azimuth_deg = -90, keys[0].zoom = 1;
  keys[1].t = 0.3, keys[1].azimuth_deg = -45, keys[1].elevation_deg = 30, keys[1].zoom = 2;
  keys[2].t = 0.5, keys[2].azimuth_deg = 0, keys[2].zoom = 1.5, keys[2].pan = {0.1, 0};
  const CameraPath path(keys, {true, 30}, UnitCube(), 16.0 / 9);
  const double h = 1e-6;
  for (double t : {0.3, 0.5}) {
    const Eigen::Vector3d left = (path.At(t).eye - path.At(t - h).eye) / h;
    const Eigen::Vector3d right = (path.At(t + h).eye - path.At(t).eye) / h;
    EXPECT_LT((left - right).norm(), 1e-3 * (1 + left.norm())) << t;
  }
  // Held after the last key.
  EXPECT_TRUE(path.At(0.5).eye.isApprox(path.At(2.0).eye, 1e-12));
  // Keys are met exactly: at t = 0.3 the view comes from azimuth -45, elevation 30.
  const Camera c = path.At(0.3);
  EXPECT_TRUE((c.eye - c.target).normalized().isApprox(EyeDirection(-45, 30), 1e-9));
}

TEST(CameraPath, ZoomTwoHalvesTheFittedHeight) {
  CameraKey k;
  const CameraPath one({k}, {}, UnitCube(), 1.0);
  k.zoom = 2;
  const CameraPath two({k}, {}, UnitCube(), 1.0);
  EXPECT_NEAR(two.At(0).ortho_height * 2, one.At(0).ortho_height, 1e-12);
  // The fitted side view of a unit cube with 5 % margins: 1 / 0.9.
  EXPECT_NEAR(one.At(0).ortho_height, 1 / 0.9, 1e-9);
}

}  // namespace
}  // namespace crashreel::render

namespace crashreel::render {
namespace {

// x'' = w^2 (r t - x) - 2 w x' from rest at 0: x(t) = r t - 2 r / w + (2 r / w + r t) e^(-w t).
double RampResponse(double r, double w, double t) {
  return r * t - 2 * r / w + (2 * r / w + r * t) * std::exp(-w * t);
}

TEST(FollowPath, ARampIsFollowedExactlyWhateverTheSampling) {
  const double r = 6, tau = 0.005, w = 1 / tau;  // 6 m/s, a head's speed into a seat back
  for (double dt : {1e-4, 1e-3, 7e-3}) {
    std::vector<double> times;
    std::vector<Eigen::Vector3d> p;
    for (int k = 0; k * dt <= 0.05; ++k) {
      times.push_back(k * dt);
      p.push_back(Eigen::Vector3d(r * k * dt, 0, -0.5 * r * k * dt));
    }
    const FollowPath follow(times, p, tau);
    for (std::size_t k = 0; k < times.size(); ++k) {
      const double x = RampResponse(r, w, times[k]);
      EXPECT_NEAR(follow.At(times[k]).x(), x, 1e-12) << dt << " " << k;
      EXPECT_NEAR(follow.At(times[k]).z(), -0.5 * x, 1e-12) << dt << " " << k;
    }
    // The lag behind a ramp settles to 2 r tau (after 10 time constants within 2 r tau e^-10).
    EXPECT_NEAR(p.back().x() - follow.At(times.back()).x(), 2 * r * tau, 3e-5);
  }
}

TEST(FollowPath, AnImpactIsSmoothedWithoutOvershoot) {
  // 0.3 m in 1 ms, then still (a head stopped by a seat back, seen from the sled): the camera
  // settles on the end without passing it, its velocity never above the input's.
  std::vector<double> times = {0, 0.010, 0.011, 0.2};
  std::vector<Eigen::Vector3d> p = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                    Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(0.3, 0, 0)};
  const FollowPath follow(times, p, 0.005);
  double last = 0;
  for (double t = 0; t <= 0.2; t += 1e-4) {
    const double x = follow.At(t).x();
    EXPECT_LE(x, 0.3 + 1e-12) << t;
    EXPECT_GE(x, last - 1e-12) << t;
    last = x;
  }
  EXPECT_NEAR(follow.At(0.2).x(), 0.3, 1e-6);
  // Without smoothing the offset is the path itself; outside the samples it holds.
  const FollowPath rigid(times, p, 0);
  EXPECT_NEAR(rigid.At(0.0105).x(), 0.15, 1e-12);
  EXPECT_DOUBLE_EQ(rigid.At(-1).x(), 0);
  EXPECT_DOUBLE_EQ(rigid.At(5).x(), 0.3);
}

}  // namespace
}  // namespace crashreel::render
