// Scene building without GL: body poses in the sled and ground frames, draw lists, framing
// points.
#include "render/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/kinematics/units.hpp"

namespace crashreel::render {
namespace {

Model TwoSampleModel() {
  Model m;
  SegmentTrack head;
  head.times = {0, 1};
  head.poses = {Pose::FromBryant({1, 0, -1}, {}), Pose::FromBryant({2, 0, -1}, {0, kPi / 2, 0})};
  m.poses.order = {"head"};
  m.poses.segments["head"] = head;
  SegmentTrack sled;
  sled.times = {0, 1};
  sled.poses = {Pose::FromBryant({0, 0, 0}, {}), Pose::FromBryant({10, 0, 0}, {0, 0, kPi / 2})};
  m.sled = sled;
  m.bodies.push_back(
      {"head", 0, Anchor::kSegment, "head", Pose::FromBryant({0.1, 0, 0}, {}), {1, 0, 0}});
  m.bodies.push_back({"seat", 0, Anchor::kSled, "", Pose::FromBryant({0, 0, 0.5}, {}), {0, 1, 0}});
  m.bodies.push_back({"wall", 0, Anchor::kGround, "", Pose::FromBryant({20, 0, 0}, {}), {0, 0, 1}});
  return m;
}

TEST(SceneBuilding, BodyPosesInBothFrames) {
  const Model m = TwoSampleModel();
  const double t = 0.5;
  // Independently: the sled at t is x = 5 m, turned 45 deg about z; the head at x = 1.5,
  // pitched 45 deg; the offset is 0.1 m along the head's own x.
  const Eigen::Matrix3d r_sled = BryantToMatrix({0, 0, kPi / 4});
  const Eigen::Matrix3d r_head = BryantToMatrix({0, kPi / 4, 0});
  const Eigen::Vector3d head_in_sled =
      Eigen::Vector3d(1.5, 0, -1) + r_head * Eigen::Vector3d(0.1, 0, 0);
  EXPECT_TRUE(m.BodyPose(m.bodies[0], t, Frame::kSled).p.isApprox(head_in_sled, 1e-12));
  EXPECT_TRUE(m.BodyPose(m.bodies[0], t, Frame::kGround)
                  .p.isApprox(Eigen::Vector3d(5, 0, 0) + r_sled * head_in_sled, 1e-12));
  EXPECT_TRUE(m.BodyPose(m.bodies[0], t, Frame::kGround)
                  .q.toRotationMatrix()
                  .isApprox(r_sled * r_head, 1e-12));
  // Sled-attached: fixed in the sled view, carried in the ground view.
  EXPECT_TRUE(m.BodyPose(m.bodies[1], t, Frame::kSled).p.isApprox(Eigen::Vector3d(0, 0, 0.5)));
  EXPECT_TRUE(
      m.BodyPose(m.bodies[1], t, Frame::kGround)
          .p.isApprox(Eigen::Vector3d(5, 0, 0) + r_sled * Eigen::Vector3d(0, 0, 0.5), 1e-12));
  // Ground-attached: fixed in the ground view, moving backwards through the sled view.
  EXPECT_TRUE(m.BodyPose(m.bodies[2], t, Frame::kGround).p.isApprox(Eigen::Vector3d(20, 0, 0)));
  EXPECT_TRUE(m.BodyPose(m.bodies[2], t, Frame::kSled)
                  .p.isApprox(r_sled.transpose() * Eigen::Vector3d(15, 0, 0), 1e-12));
}

TEST(SceneBuilding, DrawListCarriesPosesAndLineColours) {
  Model m = TwoSampleModel();
  m.bodies[1].decoration = true;
  Style style;
  style.mode = Mode::kHiddenLine;
  const DrawList list = BuildDrawList(m, 0.5, Frame::kGround, Camera{}, style);
  ASSERT_EQ(list.items.size(), 3u);
  EXPECT_TRUE(list.items[0].model.cast<double>().isApprox(
      m.BodyPose(m.bodies[0], 0.5, Frame::kGround).Matrix(), 1e-6));
  EXPECT_TRUE(list.items[0].line_color.isApprox(Eigen::Vector3f(0.7f, 0, 0)));  // darkened
  EXPECT_TRUE(list.items[1].line_color.isApprox(Eigen::Vector3f(0, 1, 0)));     // decoration
  EXPECT_TRUE(list.items[1].decoration);
}

TEST(SceneBuilding, FramingPointsFollowTheMotionAndSkipDecorations) {
  Model m = TwoSampleModel();
  Mesh point;
  point.positions = {Eigen::Vector3f::Zero()};
  point.edges = {{0, 0}};
  m.bodies[2].decoration = true;
  const auto points = FramingPoints(m, {point}, {0, 1}, Frame::kSled, 3);
  Eigen::AlignedBox3d box;
  for (const auto& p : points) box.extend(p);
  // The head (offset 0.1 m along its x) goes from x = 1.1 to x = 2 (pitched 90 deg at the
  // end: its x points to -z); the seat stays at z = 0.5; the ground wall is left out.
  EXPECT_NEAR(box.min().x(), 0, 1e-12);  // the seat
  EXPECT_NEAR(box.max().x(), 2, 1e-9);
  EXPECT_NEAR(box.max().z(), 0.5, 1e-12);
  EXPECT_NEAR(box.min().z(), -1.1, 1e-9);
}

TEST(Traces, ASegmentPointFollowsItsSamplesUpToTheInstant) {
  Model m = TwoSampleModel();
  SegmentTrack& head = m.poses.segments["head"];
  head.times = {0, 0.5, 1};
  head.poses = {Pose::FromBryant({1, 0, -1}, {}), Pose::FromBryant({1.5, 0, -1}, {0, kPi / 4, 0}),
                Pose::FromBryant({2, 0, -1}, {0, kPi / 2, 0})};
  Trace trace;
  trace.segment = "head";
  trace.offset = {0.1, 0, 0};
  // At 0.75 s: the samples at 0 and 0.5, then the point at 0.75 itself.
  const auto lines = TracePolylines(m, trace, 0.75, Frame::kSled);
  ASSERT_EQ(lines.size(), 1u);
  ASSERT_EQ(lines[0].points.size(), 3u);
  const Eigen::Vector3d at_half =
      Eigen::Vector3d(1.5, 0, -1) + BryantToMatrix({0, kPi / 4, 0}) * Eigen::Vector3d(0.1, 0, 0);
  EXPECT_TRUE(lines[0].points[0].isApprox(Eigen::Vector3f(1.1f, 0, -1), 1e-6f));
  EXPECT_TRUE(lines[0].points[1].cast<double>().isApprox(at_half, 1e-6));
  const Pose at = head.Sample(0.75);
  EXPECT_TRUE(lines[0].points[2].cast<double>().isApprox(at * Eigen::Vector3d(0.1, 0, 0), 1e-6));
  // A trail of 0.3 s keeps the samples after 0.45 s: 0.5 and the instant.
  trace.trail = 0.3;
  const auto trail = TracePolylines(m, trace, 0.75, Frame::kSled);
  ASSERT_EQ(trail.size(), 1u);
  EXPECT_EQ(trail[0].points.size(), 2u);
  // In the ground frame the sled's motion is added: the sled at 0.5 s is at x = 5, turned
  // 45 degrees about z.
  trace.trail = 0;
  const auto ground = TracePolylines(m, trace, 0.75, Frame::kGround);
  const Eigen::Vector3d half_ground =
      Eigen::Vector3d(5, 0, 0) + BryantToMatrix({0, 0, kPi / 4}) * at_half;
  EXPECT_TRUE(ground[0].points[1].cast<double>().isApprox(half_ground, 1e-6));
  // Before the first sample, nothing; at the first, a single point is no line.
  EXPECT_TRUE(TracePolylines(m, trace, -0.1, Frame::kSled).empty());
  EXPECT_TRUE(TracePolylines(m, trace, 0, Frame::kSled).empty());
  // BuildDrawList carries the model's traces.
  m.traces.push_back(trace);
  EXPECT_EQ(BuildDrawList(m, 0.75, Frame::kSled, Camera{}, Style{}).polylines.size(), 1u);
}

TEST(Traces, AMarkersPathBreaksAtItsGaps) {
  Model m;
  PointTrack p;
  p.name = "A";
  p.time = TimeBase::Uniform(0, 0.1, 8);
  const double nan = std::nan("");
  for (int k = 0; k < 8; ++k)
    p.positions.push_back(k == 3 || k == 4 ? Eigen::Vector3d(nan, nan, nan)
                                           : Eigen::Vector3d(0.1 * k, 0, 0));
  m.points.push_back(p);
  Trace trace;
  trace.anchor = Anchor::kPoint;
  trace.point = 0;
  const auto lines = TracePolylines(m, trace, 0.7, Frame::kSled);
  // Samples 0-2, then 5-7 (the instant 0.7 is sample 7 itself, repeated at the end).
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].points.size(), 3u);
  EXPECT_FLOAT_EQ(lines[0].points.back().x(), 0.2f);
  EXPECT_FLOAT_EQ(lines[1].points.front().x(), 0.5f);
  EXPECT_FLOAT_EQ(lines[1].points.back().x(), 0.7f);
}

}  // namespace
}  // namespace crashreel::render

namespace crashreel::render {
namespace {

// A belt from a sled anchor to two points of the head (segment pose from TwoSampleModel: at
// t = 0 at (1, 0, -1), unrotated).
Belt StraightBelt() {
  Belt belt;
  belt.width = 0.2;
  belt.color = {0, 0, 1};
  belt.path.push_back({Anchor::kSled, "", {0, 0, -1}});
  belt.path.push_back({Anchor::kSegment, "head", {0, 0, -0.5}});  // 0.5 above the head's centre
  belt.path.push_back({Anchor::kSegment, "head", {0.5, 0, -0.5}});
  return belt;
}

TEST(Belts, TheBandLiesFlatOnTheBodyHalfItsWidthEitherSide) {
  const Model m = TwoSampleModel();
  const Band band = BeltBand(m, StraightBelt(), 0, Frame::kSled);
  ASSERT_EQ(band.positions.size(), 6u);
  ASSERT_EQ(band.normals.size(), 6u);
  // The body points are at (1, 0, -1.5) and (1.5, 0, -1.5), their outward normal from the
  // head's centre (1, 0, -1) is up (-z) for the first; the tangent at the anchor and along
  // the top is in the x-z plane, so the band's width is along y: vertices at y = +-0.1.
  const Eigen::Vector3d centres[] = {{0, 0, -1}, {1, 0, -1.5}, {1.5, 0, -1.5}};
  for (std::size_t i = 0; i < 3; ++i) {
    const Eigen::Vector3d a = band.positions[2 * i].cast<double>(),
                          b = band.positions[2 * i + 1].cast<double>();
    EXPECT_TRUE(((a + b) / 2).isApprox(centres[i], 1e-6)) << i;
    EXPECT_NEAR((a - b).norm(), 0.2, 1e-6) << i;
    EXPECT_NEAR(std::abs((a - b).normalized().y()), 1.0, 1e-6) << i;
    // The face's normal is square to the band's width and to its direction.
    EXPECT_NEAR(band.normals[2 * i].cast<double>().dot((a - b).normalized()), 0, 1e-6);
  }
  // Along the top (tangent +x at the last point) the face looks up: -z.
  EXPECT_TRUE(band.normals[5].cast<double>().isApprox(Eigen::Vector3d(0, 0, -1), 1e-6));
  // At t = 1 the head has turned 90 deg about y and moved to (2, 0, -1): its point (0, 0, -0.5)
  // is at (2, 0, -1) + Ry(90) (0, 0, -0.5) = (1.5, 0, -1).
  const Band later = BeltBand(m, StraightBelt(), 1, Frame::kSled);
  EXPECT_TRUE(((later.positions[2] + later.positions[3]) / 2)
                  .cast<double>()
                  .isApprox(Eigen::Vector3d(1.5, 0, -1), 1e-6));
}

TEST(Belts, TensionColoursFromSlackToRed) {
  Belt belt = StraightBelt();
  EXPECT_EQ(BeltColor(belt, 0.5), belt.color);  // no tension channel: its own colour
  belt.tension_time = TimeBase::Uniform(0, 1, 3);
  belt.tension = {0, 1000, 4000};
  belt.tension_full = 2000;
  EXPECT_EQ(BeltColor(belt, 0), belt.color);
  // 0.5 s: 500 N of 2000, a quarter of the way to red (0.85, 0.08, 0.05).
  EXPECT_TRUE(BeltColor(belt, 0.5).isApprox(
      Eigen::Vector3f(0.25f * 0.85f, 0.25f * 0.08f, 0.75f + 0.25f * 0.05f), 1e-6f));
  EXPECT_TRUE(BeltColor(belt, 2).isApprox(Eigen::Vector3f(0.85f, 0.08f, 0.05f), 1e-6f));
  EXPECT_TRUE(BeltColor(belt, 9).isApprox(Eigen::Vector3f(0.85f, 0.08f, 0.05f), 1e-6f));
}

TEST(Belts, ShadedModeDrawsBandsTheOthersTheirOutline) {
  Model m = TwoSampleModel();
  m.belts.push_back(StraightBelt());
  const DrawList shaded = BuildDrawList(m, 0, Frame::kSled, Camera{}, Style{});
  EXPECT_EQ(shaded.bands.size(), 1u);
  EXPECT_TRUE(shaded.polylines.empty());
  Style wire;
  wire.mode = Mode::kWireframe;
  const DrawList lines = BuildDrawList(m, 0, Frame::kSled, Camera{}, wire);
  EXPECT_TRUE(lines.bands.empty());
  ASSERT_EQ(lines.polylines.size(), 1u);
  // One edge out, the other back, closed: 3 + 3 + 1 points.
  EXPECT_EQ(lines.polylines[0].points.size(), 7u);
  EXPECT_EQ(lines.polylines[0].points.front(), lines.polylines[0].points.back());
}

}  // namespace
}  // namespace crashreel::render

namespace crashreel::render {
namespace {

TEST(Compare, AGhostMovesWithTheComparedRunAndCarriesItsAlpha) {
  Model m = TwoSampleModel();
  PoseTrack other;
  other.order = {"head"};
  other.segments["head"].times = {0, 1};
  other.segments["head"].poses = {Pose::FromBryant({5, 0, -1}, {}),
                                  Pose::FromBryant({7, 0, -1}, {})};
  m.compared.push_back(other);
  Body ghost = m.bodies[0];  // the head, offset 0.1 along x
  ghost.run = 1;
  ghost.alpha = 0.3f;
  m.bodies.push_back(ghost);
  EXPECT_TRUE(m.BodyPose(m.bodies.back(), 0.5, Frame::kSled)
                  .p.isApprox(Eigen::Vector3d(6.1, 0, -1), 1e-12));
  const DrawList list = BuildDrawList(m, 0.5, Frame::kSled, Camera{}, Style{});
  ASSERT_EQ(list.items.size(), 4u);
  EXPECT_FLOAT_EQ(list.items[0].alpha, 1.0f);
  EXPECT_FLOAT_EQ(list.items[3].alpha, 0.3f);
  EXPECT_NEAR(list.items[3].model(0, 3), 6.1f, 1e-5f);
  // The compared run's samples count for framing.
  Mesh point;
  point.positions = {Eigen::Vector3f::Zero()};
  point.triangles = {{0, 0, 0}};
  m.bodies.erase(m.bodies.begin(), m.bodies.begin() + 3);  // the ghost alone
  double furthest = 0;
  for (const auto& p : FramingPoints(m, {point}, {0, 1}, Frame::kSled, 3))
    furthest = std::max(furthest, p.x());
  EXPECT_NEAR(furthest, 7.1, 1e-9);
}

}  // namespace
}  // namespace crashreel::render
