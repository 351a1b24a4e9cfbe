// `force_scale:` and `forces:` as a scene reads them, and the messages for what it refuses.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/scene.hpp"
#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"
#include "tests/test_support.hpp"

namespace crashreel {
namespace {

using ::testing::HasSubstr;

class ForcesScene : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::ScratchDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    test::WriteFile(dir_, "poses.csv", "time_s,segment,x_m,y_m,z_m,phi1_deg,phi2_deg,phi3_deg\n");
  }
  SceneSpec Load(const std::string& text) {
    return LoadScene(test::WriteFile(dir_, "scene.yaml", "poses: poses.csv\n" + text));
  }
  std::string ErrorOf(const std::string& text) {
    try {
      Load(text);
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  }
  std::filesystem::path dir_;
};

TEST_F(ForcesScene, ReadsTheScaleAndEveryKindOfForce) {
  const SceneSpec s = Load(
      "units: in\n"
      "force_scale: 500 lbf per in\n"
      "forces:\n"
      "  - { contact: bulkhead_head_skull }\n"
      "  - { contact: seat_ahead_right_thigh_thigh, y: 6 }\n"
      "  - { belt: lap_belt }\n"
      "  - { force: head_f, direction: [-2, 0, 0], segment: head, point: [4, 0, 0] }\n"
      "  - { components: [fx, fz], sled: [30, 0, -40], pull: true, color: \"#00ff00\" }\n");
  ASSERT_TRUE(s.force_scale);
  EXPECT_DOUBLE_EQ(s.force_scale->metres_per_newton, kInch / (500 * kPoundForce));
  EXPECT_EQ(s.force_scale->force, 500);
  EXPECT_EQ(s.force_scale->force_unit, "lbf");
  ASSERT_EQ(s.forces.size(), 5u);
  EXPECT_EQ(s.forces[0].kind, ForceSpec::Kind::kContact);
  EXPECT_EQ(s.forces[0].contact, "bulkhead_head_skull");
  EXPECT_DOUBLE_EQ(s.forces[1].y, 6 * kInch);
  EXPECT_EQ(s.forces[2].kind, ForceSpec::Kind::kBelt);
  EXPECT_EQ(s.forces[3].kind, ForceSpec::Kind::kChannels);
  EXPECT_EQ(s.forces[3].direction, Eigen::Vector3d(-1, 0, 0));
  EXPECT_EQ(s.forces[3].at.segment, "head");
  EXPECT_TRUE(s.forces[3].at.point.isApprox(Eigen::Vector3d(4, 0, 0) * kInch));
  EXPECT_EQ(s.forces[4].components, (std::vector<std::string>{"fx", "fz"}));
  EXPECT_EQ(s.forces[4].at.on, BeltSpec::PathPoint::On::kSled);
  EXPECT_TRUE(s.forces[4].pull);
  // A number on the length side, and SI.
  EXPECT_DOUBLE_EQ(Load("force_scale: 2 kN per 5 cm\n").force_scale->metres_per_newton,
                   0.05 / 2000);
}

TEST_F(ForcesScene, RefusesWhatItCannotDraw) {
  EXPECT_THAT(ErrorOf("force_scale: 500 lbf\n"),
              HasSubstr("scene.yaml:2: force_scale: '500 lbf' has no ' per '"));
  EXPECT_THAT(ErrorOf("force_scale: 500 lbf per s\n"),
              HasSubstr("force_scale: 's' is not a unit of length (one of"));
  EXPECT_THAT(ErrorOf("force_scale: 500 in per in\n"),
              HasSubstr("force_scale: 'in' is not a unit of force"));
  EXPECT_THAT(ErrorOf("force_scale: lbf per in\n"),
              HasSubstr("force_scale: 'lbf' does not start with a number"));
  EXPECT_THAT(ErrorOf("force_scale: -5 N per m\n"), HasSubstr("is not a positive force"));
  EXPECT_THAT(ErrorOf("forces:\n  - { contact: a }\n"),
              HasSubstr("scene.yaml:3: forces need force_scale:"));
  const std::string scale = "force_scale: 1 N per m\n";
  EXPECT_THAT(ErrorOf(scale + "forces:\n  - { contact: a, belt: b }\n"),
              HasSubstr("scene.yaml:4: a forces entry needs one of contact:"));
  EXPECT_THAT(ErrorOf(scale + "forces:\n  - { force: f, segment: head }\n"),
              HasSubstr("forces.force needs direction:"));
  EXPECT_THAT(ErrorOf(scale + "forces:\n  - { force: f, direction: [1, 0, 0] }\n"),
              HasSubstr("forces: channels need their point of action"));
  EXPECT_THAT(ErrorOf(scale + "forces:\n  - { contact: c, segment: head }\n"),
              HasSubstr("forces: a contact has its own point of action"));
  EXPECT_THAT(ErrorOf(scale + "forces:\n  - { components: [a], sled: [0, 0, 0] }\n"),
              HasSubstr("forces.components must be [x, z] or [x, y, z] channel names"));
  EXPECT_THAT(ErrorOf(scale + "forces:\n  - { force: f, direction: [0, 0, 0], sled: [0, 0, 0] }\n"),
              HasSubstr("forces.direction must not be [0, 0, 0]"));
  EXPECT_THAT(ErrorOf(scale + "forces:\n  - { belt: b, y: 2 }\n"),
              HasSubstr("forces.y is a contact's lateral place"));
  EXPECT_THAT(ErrorOf(scale + "forces:\n  - { contact: c, pont: 2 }\n"),
              HasSubstr("unknown key 'pont'"));
}

}  // namespace
}  // namespace crashreel
