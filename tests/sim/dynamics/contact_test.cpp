// The penetration depth of an ellipse into a surface's solid (SolidContact): closed forms for
// circles at a face and at a corner, and, for ellipses anywhere near an edge, the definition
// itself evaluated by brute force (the least support gap over 20,000 push directions).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sim/dynamics/model.hpp"

namespace crashreel::dynamics {
namespace {

// A face along +x through the origin, the occupant above it (normal −z, z down), its solid
// below and, with `top` finite, only for x <= top.
Surface Face(double top) {
  Surface s;
  s.origin = Eigen::Vector2d::Zero();
  s.tangent = Eigen::Vector2d::UnitX();
  s.normal = -Eigen::Vector2d::UnitY();
  s.s_max = top;
  return s;
}

TEST(SolidContact, CircleOnTheFaceAndAtTheCorner) {
  const Eigen::Matrix2d axes = Eigen::Matrix2d::Identity();
  // On the face, far from the edge: the plane depth, pushed along the normal.
  SolidTouch t = SolidContact(Face(0), Eigen::Vector2d(-0.5, -0.05), axes, 0.1, 0.1);
  EXPECT_NEAR(t.depth, 0.05, 1e-12);
  EXPECT_NEAR((t.push - Eigen::Vector2d(0, -1)).norm(), 0, 1e-12);
  EXPECT_NEAR((t.point - Eigen::Vector2d(-0.5, 0.05)).norm(), 0, 1e-12);
  // Past the edge, the corner 0.05 from the centre of a 0.1 circle: 0.05 deep, pushed away from
  // the corner through the centre (0.6, −0.8), touching at the circle's point nearest it.
  t = SolidContact(Face(0), Eigen::Vector2d(0.03, -0.04), axes, 0.1, 0.1);
  EXPECT_NEAR(t.depth, 0.05, 1e-9);
  EXPECT_NEAR((t.push - Eigen::Vector2d(0.6, -0.8)).norm(), 0, 1e-5);
  EXPECT_NEAR((t.point - Eigen::Vector2d(-0.03, 0.04)).norm(), 0, 1e-5);
  // Beyond the edge and clear of the corner (0.15 from the centre): apart.
  t = SolidContact(Face(0), Eigen::Vector2d(0.09, -0.12), axes, 0.1, 0.1);
  EXPECT_LT(t.depth, 0);
  // Over the solid, above the face: apart by the gap.
  t = SolidContact(Face(0), Eigen::Vector2d(-0.3, -0.13), axes, 0.1, 0.1);
  EXPECT_NEAR(t.depth, -0.03, 1e-12);
}

// The definition: depth = min over pushes u (u·n >= 0) of h_solid(u) + reach(−u) − centre·u.
double BruteForceDepth(const Surface& s, const Eigen::Vector2d& centre, const Eigen::Matrix2d& r,
                       double a, double c) {
  double best = 1e300;
  for (int i = 0; i <= 20000; ++i) {
    const double phi = -1.5707963267948966 + 3.141592653589793 * i / 20000;
    const Eigen::Vector2d u = std::cos(phi) * s.normal + std::sin(phi) * s.tangent;
    const double along = u.dot(s.tangent);
    const double h = s.origin.dot(u) + (along > 0 ? s.s_max * along : s.s_min * along);
    const Eigen::Vector2d l = r.transpose() * -u;
    const double reach = std::sqrt(a * a * l.x() * l.x() + c * c * l.y() * l.y());
    best = std::min(best, h + reach - centre.dot(u));
  }
  return best;
}

TEST(SolidContact, EllipsesNearAnEdgeMatchTheDefinition) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> position(-0.15, 0.15), angle(-3.14159, 3.14159);
  std::uniform_real_distribution<double> axis(0.03, 0.2);
  Surface s = Face(0);
  s.s_min = -0.4;  // a strip: both edges
  int overlapping = 0;
  for (int k = 0; k < 400; ++k) {
    const Eigen::Vector2d centre(position(random), position(random));
    const Eigen::Matrix2d r = PitchMatrix(angle(random));
    const double a = axis(random), c = axis(random);
    const double expected = BruteForceDepth(s, centre, r, a, c);
    const SolidTouch t = SolidContact(s, centre, r, a, c);
    if (expected > 0) {
      ++overlapping;
      // 20,000 directions resolve the minimum to about 1e-8 m.
      EXPECT_NEAR(t.depth, expected, 1e-6) << k;
      EXPECT_NEAR(t.push.norm(), 1, 1e-9) << k;
    } else {
      EXPECT_LE(t.depth, 1e-9) << k;  // apart: no force
    }
  }
  std::printf("%d of 400 random ellipses overlap the solid\n", overlapping);
  EXPECT_GT(overlapping, 100);
}

// A force-deflection table: linear from the origin through its points and on with the last
// slope; its energy the exact area under that line (trapezoids), whose derivative is the force.
TEST(ForceLaw, TableIsLinearBetweenItsPointsAndItsEnergyTheArea) {
  ForceLaw law;
  law.kind = ForceLaw::Kind::kTable;
  law.table_x = {0.01, 0.03, 0.04};
  law.table_f = {100, 300, 1300};
  EXPECT_EQ(law.Force(0), 0);
  EXPECT_EQ(law.Force(-0.01), 0);
  EXPECT_NEAR(law.Force(0.005), 50, 1e-12);   // first segment, from the origin
  EXPECT_NEAR(law.Force(0.01), 100, 1e-12);   // a point
  EXPECT_NEAR(law.Force(0.02), 200, 1e-12);   // between points
  EXPECT_NEAR(law.Force(0.035), 800, 1e-12);  // the steep last segment
  EXPECT_NEAR(law.Force(0.05), 2300, 1e-9);   // beyond: on at 100,000 N/m
  // Areas: 0.5 J to the first point, + 4 J to the second, + 8 J to the third, + 18 J to 0.05.
  EXPECT_NEAR(law.Energy(0.01), 0.5, 1e-12);
  EXPECT_NEAR(law.Energy(0.02), 0.5 + 1.5, 1e-12);
  EXPECT_NEAR(law.Energy(0.04), 0.5 + 4 + 8, 1e-12);
  EXPECT_NEAR(law.Energy(0.05), 0.5 + 4 + 8 + 18, 1e-9);
  for (const double d : {0.003, 0.017, 0.0333, 0.047}) {
    const double h = 1e-7;
    EXPECT_NEAR((law.Energy(d + h) - law.Energy(d - h)) / (2 * h), law.Force(d), 1e-4) << d;
  }
  // One point: a linear spring of that slope, the polynomial law's k1 to rounding.
  ForceLaw linear, k1;
  linear.kind = ForceLaw::Kind::kTable;
  linear.table_x = {0.0254};
  linear.table_f = {711.7};
  k1.k1 = 711.7 / 0.0254;
  for (const double d : {0.001, 0.0254, 0.09}) {
    EXPECT_NEAR(linear.Force(d), k1.Force(d), 1e-9 * k1.Force(d)) << d;
    EXPECT_NEAR(linear.Energy(d), k1.Energy(d), 1e-9 * k1.Energy(d)) << d;
  }
}

}  // namespace
}  // namespace crashreel::dynamics
