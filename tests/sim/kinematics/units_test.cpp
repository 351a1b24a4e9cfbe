#include "sim/kinematics/units.hpp"

#include <gtest/gtest.h>

namespace crashreel {
namespace {

TEST(Units, LengthFactorsAreExactDefinitions) {
  EXPECT_EQ(*LengthToMetres("m"), 1.0);
  EXPECT_EQ(*LengthToMetres("mm"), 0.001);
  EXPECT_EQ(*LengthToMetres("in"), 0.0254);
  EXPECT_EQ(*LengthToMetres("ft"), 0.3048);
  EXPECT_DOUBLE_EQ(*LengthToMetres("ft") / *LengthToMetres("in"), 12.0);
  EXPECT_FALSE(LengthToMetres("inch"));
  EXPECT_FALSE(LengthToMetres("M"));
}

TEST(Units, TimeAndAngle) {
  EXPECT_EQ(*TimeToSeconds("ms"), 0.001);
  EXPECT_EQ(*TimeToSeconds("s"), 1.0);
  EXPECT_FALSE(TimeToSeconds("us"));
  EXPECT_DOUBLE_EQ(*AngleToRadians("deg") * 180.0, kPi);
  EXPECT_EQ(*AngleToRadians("rad"), 1.0);
  EXPECT_FALSE(AngleToRadians("grad"));
}

}  // namespace
}  // namespace crashreel
