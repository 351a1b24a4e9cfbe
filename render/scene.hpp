#pragma once
/// @file
/// GL-free scene building (MuJoCo's mjv half): a model of rigid bodies moved by pose tracks,
/// turned into a draw list for one instant in the chosen reference frame. Unit tests inspect
/// draw lists without GL; the back end (renderer.hpp) only draws them.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "render/camera.hpp"
#include "sim/kinematics/mesh.hpp"
#include "sim/kinematics/pose_track.hpp"
#include "sim/kinematics/run.hpp"

namespace crashreel::render {

enum class Mode { kShaded, kWireframe, kHiddenLine };
/// The frame the camera rides: the sled (occupant moves relative to the seat) or the ground.
enum class Frame { kSled, kGround };
/// What a body is fixed to: a segment's pose track, the sled, the ground, or a point track (a
/// marker drawn as a small sphere, translated to the point, hidden in the point's gaps).
enum class Anchor { kSegment, kSled, kGround, kPoint };

struct Body {
  std::string name;
  std::size_t mesh = 0;  ///< index into the mesh list given to the renderer
  Anchor anchor = Anchor::kSled;
  std::string segment;  ///< for kSegment: the pose-track segment that moves it
  Pose offset;          ///< X_AnchorGeometry: geometry frame in the segment/sled/ground frame
  Eigen::Vector3f color{0.8f, 0.8f, 0.8f};
  /// Grid lines and other aids: drawn in their own colour in every mode, left out of framing.
  bool decoration = false;
  std::size_t point = 0;  ///< for kPoint: index into Model::points
  /// For kSegment: the run whose pose track moves it, 0 for Model::poses, k for
  /// Model::compared[k - 1] (a second run drawn as a ghost).
  std::size_t run = 0;
  float alpha = 1;  ///< below 1: translucent (a ghost), drawn after the opaque bodies
};

/// The path of a point over time (`traces:`): a point fixed in a segment (`offset` in the
/// segment's frame, e.g. its mass centre or the head's forward extreme) or a point track (a
/// marker), drawn as a line through its positions from the start (or the last `trail`
/// seconds) up to the frame's instant, in the frame the camera rides.
struct Trace {
  Anchor anchor = Anchor::kSegment;                  ///< kSegment or kPoint
  std::string segment;                               ///< for kSegment
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< for kSegment: the point, segment frame
  std::size_t point = 0;                             ///< for kPoint: index into Model::points
  double trail = 0;                                  ///< seconds; 0 = the whole path so far
  Eigen::Vector3f color{0.85f, 0.1f, 0.1f};
  float width = 2;  ///< pixels at 720p lines (scaled with the frame as lines are)
};

/// A point of a belt's path: an anchor on the sled or the ground, or a point fixed in a segment
/// (where the webbing lies on the body).
struct BeltPoint {
  Anchor anchor = Anchor::kSled;                    ///< kSled, kGround or kSegment
  std::string segment;                              ///< for kSegment
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< metres, in the anchor's frame
};

/// Webbing (`belts:`): a band of `width` along a path of anchors and body points, its face
/// against the body. Colour: `color`, or, with a tension channel, from `color` (slack) to red
/// at `tension_full`.
struct Belt {
  std::string name;
  std::vector<BeltPoint> path;
  double width = 0.05;  ///< m
  Eigen::Vector3f color{0.23f, 0.35f, 0.55f};
  std::shared_ptr<const TimeBase> tension_time;  ///< empty: no tension colouring
  std::vector<double> tension;                   ///< N, at tension_time
  double tension_full = 0;                       ///< N: the tension drawn full red
  /// Arrows of the tension at the path's end anchors, each pulling its anchor along the
  /// webbing (towards its neighbour on the path); needs a tension channel.
  bool arrows = false;
};

/// A force drawn as an arrow (`forces:`): a magnitude over time along a direction, at a point
/// of action. A push (a contact's force on the occupant) ends at the point, a pull (a belt's
/// on its anchor) starts there; its length is the force times Model::force_scale.
struct ForceArrow {
  std::string name;
  std::shared_ptr<const TimeBase> time;
  std::vector<double> force;  ///< N at `time`; zero, negative or not finite: no arrow then
  BeltPoint at;               ///< the point of action, fixed in its anchor's frame
  /// Per sample of `time` instead of at.point (a simulated contact's point of action, with
  /// at.anchor kSled: the sled frame); empty: at.point.
  std::vector<Eigen::Vector3d> points;
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< unit, in at's anchor frame
  std::vector<Eigen::Vector3d> directions;  ///< per sample instead (unit, at's anchor frame)
  bool push = true;                         ///< the arrow ends at the point; false: it starts there
  Eigen::Vector3f color{0.93f, 0.42f, 0.0f};
  /// A contact's penetration depth and the dent's ends (where its ellipse crosses the
  /// undeformed face, within the face: signed distances from the point along the direction
  /// crossed with +y) per sample, m: the struck surface is drawn dented (Arrow::dent); empty:
  /// no dent.
  std::vector<double> deflection, dent_lo, dent_hi;
};

/// A mesh whose vertices move on their own (a deformable part of an LS-DYNA deck drawn from
/// its moving nodes): vertex i follows point track `vertex_point[i]` (kFixed: it keeps the
/// mesh's own position). Its body is fixed to the frame the points are given in, so the
/// vertices are those points' coordinates.
struct Deformable {
  static constexpr std::uint32_t kFixed = 0xffffffffu;
  std::size_t mesh = 0;
  std::vector<std::uint32_t> vertex_point;
};

/// Bodies plus the motion that drives them. Occupant poses are in the sled frame; the sled
/// track (optional) is the sled frame in the ground frame.
struct Model {
  std::vector<Body> bodies;
  PoseTrack poses;
  std::optional<SegmentTrack> sled;
  std::vector<PointTrack> points;
  Frame points_frame = Frame::kSled;  ///< the frame point coordinates are given in
  std::vector<Trace> traces;
  std::vector<Belt> belts;
  /// Other runs' occupant poses (sled frame), for bodies with Body::run > 0 (`compare:`).
  std::vector<PoseTrack> compared;
  /// Meshes re-shaped every frame (DeformMesh); their bodies are ordinary kSled/kGround ones.
  std::vector<Deformable> deformables;
  std::vector<ForceArrow> forces;
  double force_scale = 0;  ///< arrow length per force, m/N; 0: no arrows

  /// X_FrameGeometry of a body at time t (seconds).
  Pose BodyPose(const Body& body, double t, Frame frame) const;
  /// Whether the body is there at time t (a point body is not in its track's gaps or outside
  /// its samples).
  bool Shown(const Body& body, double t) const;
};

struct Style {
  Mode mode = Mode::kShaded;
  Eigen::Vector3f background{1, 1, 1};
};

struct DrawItem {
  std::size_t mesh = 0;
  Eigen::Matrix4f model;       ///< geometry -> camera frame (metres)
  Eigen::Vector3f color;       ///< surfaces, and lines in wireframe
  Eigen::Vector3f line_color;  ///< edges in hidden-line mode and free lines
  bool decoration = false;     ///< lines only, in every mode
  float alpha = 1;             ///< below 1: blended over the opaque items, farthest first
};

/// A line through points given in the frame the camera rides (metres), drawn depth-tested
/// over the surfaces in every mode.
struct Polyline {
  std::vector<Eigen::Vector3f> points;
  Eigen::Vector3f color;
  float width = 2;  ///< pixels at 720p
};

/// A lit surface given in the frame the camera rides (metres): a triangle strip of vertex
/// pairs, with a normal per vertex (belts' webbing).
struct Band {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
  Eigen::Vector3f color;
};

/// The colour a contact's dent is drawn in (Arrow::dent): magenta, apart from the arrows'
/// orange, the belts' blue to red and the occupant's colours.
inline const Eigen::Vector3f kDentColor{0.78f, 0.05f, 0.62f};

/// A force as drawn: from `tail` to `tip` in the frame the camera rides (metres), over
/// everything (analysis marks are never hidden inside the body they load).
struct Arrow {
  Eigen::Vector3f tail, tip;
  Eigen::Vector3f color;
  double force = 0;  ///< N: |tip - tail| is force times the model's force_scale
  float width = 3;   ///< pixels at 720p
  std::string name;  ///< the force's (ForceArrow::name)
  /// The struck surface as the contact law deformed it, in the plane of the force and the
  /// sled's x-z plane, a closed outline: from the dent's lower end on the undeformed face
  /// (square to the force, `deflection` beyond the point) a parabola down to the point on each
  /// side (its vertex there) up to the upper end, and the undeformed face back; drawn over
  /// everything. Empty: no dent.
  double deflection = 0;  ///< m
  std::vector<Eigen::Vector3f> dent;
};

struct DrawList {
  std::vector<DrawItem> items;
  std::vector<Polyline> polylines;
  std::vector<Arrow> arrows;
  std::vector<Band> bands;  ///< drawn in shaded mode; the other modes get their outlines
  Camera camera;
  Style style;
};

/// The deformable's mesh at time t: `base` (the mesh as given) with each followed vertex at
/// its point's position at t (interpolated; a point in a gap or without samples leaves the
/// vertex where `base` has it). `out`'s triangles and edges are `base`'s.
void DeformMesh(const Model& model, const Deformable& deformable, const Mesh& base, double t,
                Mesh* out);

DrawList BuildDrawList(const Model& model, double t, Frame frame, const Camera& camera,
                       const Style& style);

/// A trace at time t: its positions at the samples of its track inside [t - trail, t] (all
/// before t when trail is 0), and at t itself, in `frame`; one polyline per stretch between
/// gaps of a point track. Nothing before the track's first sample.
std::vector<Polyline> TracePolylines(const Model& model, const Trace& trace, double t, Frame frame);

/// A belt at time t in `frame`: at each path point two vertices, half the width either side
/// along t x n (t the path's direction there, n the outward normal of the body under it: from
/// the segment's origin, its mass centre, to the point; anchors take their neighbour's), so
/// the webbing lies flat on the body; normals n made square to t. Its colour from its tension.
Band BeltBand(const Model& model, const Belt& belt, double t, Frame frame);
/// The belt's colour at time t: `color` blended towards red by tension / tension_full.
Eigen::Vector3f BeltColor(const Belt& belt, double t);

/// A force's arrow at time t in `frame`: its magnitude, point and direction interpolated
/// linearly between the samples about t (a point or direction of a sample without force is not
/// blended in: a contact's point is recorded only while it touches); nothing without a
/// positive force, outside the samples or without a scale.
std::optional<Arrow> ForceArrowAt(const Model& model, const ForceArrow& force, double t,
                                  Frame frame);
/// A belt's tension arrows at time t (BeltArrows: at its end anchors, along the webbing).
std::vector<Arrow> BeltArrows(const Model& model, const Belt& belt, double t, Frame frame);
/// The lines that draw an arrow for a camera: the shaft and a head of two barbs a quarter of
/// its length at 25 degrees to it, in the plane of the shaft and the image's normal (the head
/// faces the camera; an arrow along the line of sight shows as its shaft).
std::vector<Polyline> ArrowLines(const Arrow& arrow, const Camera& camera);

/// Points that bound every (non-decoration) body over `range`: each mesh's outermost vertices
/// in 98 directions, placed at up to `samples` instants (evenly spread, plus the tracks' own
/// samples, thinned to `samples`) in the given frame. Framing fits these, so a rotated long
/// segment does not inflate the view as its bounding box would. When the moving bodies times
/// 98 times the instants pass 2 million points (thousands of points drawn), the moving bodies
/// are placed at fewer instants (2 million / (98 x bodies), at least the first and the last).
/// A deformable mesh is re-shaped (DeformMesh) at up to 24 of the instants.
std::vector<Eigen::Vector3d> FramingPoints(const Model& model, const std::vector<Mesh>& meshes,
                                           TimeRange range, Frame frame, int samples = 200);

}  // namespace crashreel::render
