#pragma once
/// @file
/// Scene and occupant YAML (DESIGN.md, issue 2's contract). The reader validates every key,
/// resolves paths relative to the file, converts lengths to metres and angles to radians, and
/// throws crashreel::Error "file:line: message" for anything wrong, suggesting the nearest key
/// for a misspelt one.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/lsdyna.hpp"
#include "sim/kinematics/pose.hpp"

namespace crashreel {

enum class ViewMode { kShaded, kWireframe, kHiddenLine };
enum class RefFrame { kSled, kGround };
enum class Attach { kSled, kGround };

/// One occupant segment: geometry in its own frame, placed in the segment frame by `offset`.
struct SegmentSpec {
  std::string name;
  std::filesystem::path geometry;
  Eigen::Vector3f color{0.8f, 0.8f, 0.8f};
  Pose offset;                     ///< X_SegGeom, metres
  double metres_per_unit = 1;      ///< geometry length unit
  Eigen::Vector3d scale{1, 1, 1};  ///< per-axis scale after the unit (OpenSim scale_factors)
  int line = 0;                    ///< where the segment is defined
};

struct OccupantSpec {
  std::filesystem::path file;
  std::vector<SegmentSpec> segments;
};

/// A rigid object (seat, floor, bulkhead) fixed to the sled or to the ground.
struct ObjectSpec {
  std::string name;
  std::filesystem::path geometry;
  Attach attach = Attach::kSled;
  /// Non-empty: the object rides this segment of the run's poses instead (a structure body of
  /// `simulate`, such as a stroking seat's seat_pan, whose pose moves the seat from where it
  /// stands at rest), `placement` in the segment's frame.
  std::string segment;
  Pose placement;  ///< X_FrameObject, metres
  Eigen::Vector3f color{0.6f, 0.6f, 0.65f};
  double metres_per_unit = 1;
  Eigen::Vector3d scale{1, 1, 1};  ///< per-axis scale after the unit (OpenSim scale_factors)
  bool row = false;                ///< part of the seat row that `seat2` copies
  int line = 0;
};

/// The seed's "Seat 2": a copy of the seat row one row pitch ahead (+x, sled frame), whose back
/// is the head-strike target.
struct Seat2Spec {
  double row_pitch = 35 * 0.0254;  ///< metres
};

struct ViewSpec {
  ViewMode mode = ViewMode::kShaded;
  RefFrame ref = RefFrame::kSled;
  bool grid = true;
  std::optional<double> grid_spacing;  ///< metres; chosen from the scene units when unset
  std::optional<double> grid_z;        ///< metres; the floor plane of the grid
  Eigen::Vector3f background{1, 1, 1};
};

/// One key of a scripted camera: any subset of the camera's settings at a simulation time;
/// what a key leaves out it inherits from the key before (the first from the camera itself).
struct CameraKeySpec {
  double t = 0;                ///< seconds, or a fraction of the run when `t_is_fraction`
  bool t_is_fraction = false;  ///< written as a percentage ("50%"): scripts for any run
  std::optional<std::string> preset;
  std::optional<double> zoom, azimuth_deg, elevation_deg;
  std::optional<Eigen::Vector2d> pan;
  std::optional<Eigen::Vector3d> eye, target;  ///< metres
  int line = 0;
};

/// What the camera is fitted to, once for the whole render.
enum class CameraFit {
  kAnimation,  ///< everything the animation covers in the chosen frame
  kInitial,    ///< the first instant only
  kBounds,     ///< a given box: identical framing for every run rendered with the scene
};

/// Camera settings as written; unset optionals leave the choice to presets and fitting.
/// Explicit coordinates are in the frame the camera rides (sled or ground), metres.
/// `camera.follow`: the camera moves with a point of a segment (its origin, the mass centre, or
/// `point` in its frame), smoothed by a critically damped filter of time constant `smoothing`.
struct FollowSpec {
  std::string segment;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< metres, segment frame
  double smoothing = 0.005;                         ///< s
  int line = 0;
};

struct CameraSpec {
  std::string preset = "side";
  bool perspective = false;
  double zoom = 1;
  double azimuth_deg = 0;
  double elevation_deg = 0;
  Eigen::Vector2d pan{0, 0};  ///< fractions of the view height (right, up)
  std::optional<Eigen::Vector3d> eye, target, up;
  double fov_deg = 30;
  std::optional<double> ortho_height;  ///< metres
  CameraFit fit = CameraFit::kAnimation;
  bool fit_given = false;      ///< `fit:` or `bounds:` written (a follow camera fits the start)
  Eigen::AlignedBox3d bounds;  ///< for kBounds, metres
  std::optional<FollowSpec> follow;
  std::vector<CameraKeySpec> keys;
  std::filesystem::path file;  ///< where the camera was read (scene or camera script)
  int line = 0;
  bool Explicit() const { return eye.has_value(); }
};

struct OutputSpec {
  int width = 1280;
  int height = 720;
  int fps = 30;
  double slowdown = 1;  ///< simulated seconds are stretched by this factor
  int crf = 18;
  std::string preset = "veryfast";
  bool antialias = true;
};

struct OverlaySpec {
  bool time = true;
  std::string time_format = "t = %.3f s";  ///< printf-like, one floating conversion
  std::string time_unit = "s";             ///< s or ms: the unit t is printed in
  int time_format_line = 0;
  std::string title;
  bool frame = false;  ///< frame number as well
};

/// A run file a scene refers to: `poses: FILE` or `poses: { file, format, map, seat, object }`
/// (io/run_file.hpp reads it).
struct RunSourceSpec {
  std::filesystem::path file;
  std::string format;                        ///< empty: from the extension or contents
  std::optional<std::filesystem::path> map;  ///< mapping file for a foreign CSV
  std::string object, seat;                  ///< which occupant (ISO-MME)
  /// `units:` of an LS-DYNA file (nodout, rbdout, binout): the deck's LENGTH-TIME-MASS.
  std::optional<LsDynaUnits> units;
  int line = 0;
};

/// An OpenSim model (`model: FILE` or `model: { file, geometry: [DIR, ...] }`): the occupant's
/// segments are its bodies (each mesh attached to a body or its offset frames, placed and
/// scaled as the model says), meshes attached to ground become ground objects, and `poses`
/// (a .mot/.sto, optional: without it the model stands in its default pose) is put through its
/// kinematic tree. `geometry` adds folders to OpenSim's geometry search (io/opensim_model.hpp).
///
/// An LS-DYNA keyword deck (`model: { file: model.k, units: mm-ms-kg }`, io/lsdyna_deck.hpp):
/// each part a mesh, rigid ones (*MAT_RIGID) moved by the run's rigid body of their part id
/// (`rb<id>`, or named by the part's title), the others by their nodes in the run's nodal
/// output; `poses` (a binout, nodout or rbdout) is required and takes the deck's units when it
/// states none.
struct ModelSourceSpec {
  std::filesystem::path file;
  std::vector<std::filesystem::path> geometry_dirs;
  int line = 0;
  std::optional<LsDynaUnits> units;  ///< a keyword deck's (required for one)
};

/// The run's points (markers, targets) drawn as small spheres.
struct PointsSpec {
  std::vector<std::string> names;  ///< empty: all of them
  double size = 0.02;              ///< sphere diameter, metres
  Eigen::Vector3f color{0.85f, 0.12f, 0.12f};
  RefFrame frame = RefFrame::kSled;  ///< the frame the point coordinates are given in
  /// `source:` another run file holding the points (a test's C3D or film-analysis ISO-MME
  /// beside a simulation's poses); absent: the points of `poses:`.
  std::optional<RunSourceSpec> source;
  int line = 0;
};

/// A segment posed from three or more of the run's markers (`segments_from_markers:`;
/// sim/kinematics/rigid_fit.hpp): its pose at every marker sample is the rigid fit of the
/// markers' segment-frame coordinates, taken at the reference instant, onto their positions.
struct MarkerSegmentSpec {
  std::string segment;
  std::vector<std::string> markers;
  std::optional<double> reference_time;  ///< s; default: the first sample with all markers
  /// The segment's pose at the reference instant (`position`, `bryant_deg`); when absent, the
  /// run's own pose of the segment then, else the identity (the segment frame is then the
  /// markers' frame at that instant).
  std::optional<Pose> reference_pose;
  int line = 0;
};

/// The path of a point drawn as a line (`traces:` entries): a point fixed in a segment
/// (`segment`, `point` in the segment's frame, default its origin) or a marker of the run.
struct TraceSpec {
  std::string segment;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< metres, segment frame
  std::string marker;                               ///< a point track's name instead
  double trail = 0;                                 ///< s; 0: the whole path so far
  Eigen::Vector3f color{0.85f, 0.1f, 0.1f};
  double width = 2;  ///< pixels at 720p
  int line = 0;
};

/// A belt's webbing (`belts:` entries): a band along a path of anchors (`sled: [x, y, z]` or
/// `ground: [x, y, z]`) and points on segments (`{ segment, point }`), optionally coloured by a
/// tension channel of the run (`tension:`, full red at `tension_full`, default its peak).
struct BeltSpec {
  struct PathPoint {
    enum class On { kSled, kGround, kSegment } on = On::kSled;
    std::string segment;
    Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< metres
    int line = 0;
  };
  std::string name;
  std::vector<PathPoint> path;
  double width = 0.0508;  ///< m (2 in, the usual webbing)
  Eigen::Vector3f color{0.23f, 0.35f, 0.55f};
  std::string tension;                 ///< channel name; empty: plain colour
  std::optional<double> tension_full;  ///< N
  int line = 0;
};

/// A force drawn as an arrow (`forces:` entries), one of: a simulated run's contact (`contact:`
/// the channels' base name, e.g. bulkhead_head_skull: its _force, its point of action _px, _pz
/// and its normal force's components _fx, _fz, sled frame; `y:` its lateral place), a belt of
/// `belts:` (`belt:` its name: its tension at its end anchors), or channels of any run: `force:`
/// a magnitude along a fixed `direction:`, or `components: [x, y, z]` (channel names; [x, z]
/// for a planar run), at a point `{ segment, point }`, `sled: [x, y, z]` or `ground: [x, y, z]`
/// (the direction and components in that frame); `pull: true` starts the arrow at the point.
struct ForceSpec {
  enum class Kind { kContact, kBelt, kChannels } kind = Kind::kContact;
  std::string contact, belt;
  double y = 0;  ///< m, for a contact
  std::string force;
  std::vector<std::string> components;                  ///< 2 (x, z) or 3 (x, y, z) channel names
  BeltSpec::PathPoint at;                               ///< for channels: the point of action
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< with force:, unit
  bool pull = false;
  std::optional<Eigen::Vector3f> color;
  int line = 0;
};

/// `force_scale: 500 lbf per in`: the force that draws an arrow of one length unit.
struct ForceScaleSpec {
  double metres_per_newton = 0;
  double force = 0;        ///< the stated force in its unit (500)
  std::string force_unit;  ///< "lbf"
  double force_to_si = 1;  ///< N per force_unit
  int line = 0;
};

/// One plot of the panel: channels of the scene's run (crashreel names: head_ar, lumbar_fz...).
struct PanelPlotSpec {
  std::vector<std::string> channels;
  std::string title;                 ///< default: from the channels
  int cfc = 0;                       ///< SAE J211 class to filter with; 0: as recorded
  std::optional<double> hic_window;  ///< s; default 0.036 on head accelerations
  int line = 0;
};

/// A panel of 1-4 time histories beside (or below) the 3-D view, with a cursor at the frame's
/// time (`panel: { side, size, plots }`).
struct PanelSpec {
  bool right = true;  ///< side: right (default) or bottom
  double size = 0.4;  ///< the panel's share of the frame's width (right) or height (bottom)
  /// `source:` the run file whose channels are plotted; absent: the run of `poses:` (and, when
  /// that is a pose file without channels, the run folder it lies in).
  std::optional<RunSourceSpec> source;
  std::vector<PanelPlotSpec> plots;
  int line = 0;
};

/// A second run drawn in the same view (`compare: { run, style, alpha, color, label,
/// label_main }`): its occupant, with this scene's geometry, as a translucent ghost.
struct CompareSpec {
  RunSourceSpec run;
  /// `style: tiles`: the second run opaque in a tile of its own beside this one (1x2), both
  /// with the same camera and framing, each labelled; `ghost` (default): a translucent ghost.
  bool tiles = false;
  double alpha = 0.35;
  std::optional<Eigen::Vector3f> color;  ///< default: each segment's own colour
  std::string label;       ///< what the overlay calls the ghost (default: the run's name)
  std::string label_main;  ///< and the solid run (default: the scene's run's name)
  int line = 0;
};

/// One view of a multi-view frame (`tiles.views` entries): the scene's camera with these
/// changed, in its own mode, labelled in its corner.
struct TileSpec {
  std::optional<std::string> preset;
  std::optional<ViewMode> mode;
  std::optional<double> zoom, azimuth_deg, elevation_deg;
  std::optional<bool> perspective;
  std::optional<std::string> label;  ///< default: the preset's name; empty: none
  int line = 0;
};

/// A frame of tiles (`tiles: { layout: 2x2, views: [...] }`): columns x rows views sharing the
/// time stamp and the panel.
struct TilesSpec {
  int columns = 2, rows = 2;
  std::vector<TileSpec> views;
  int line = 0;
};

struct SceneSpec {
  std::filesystem::path file;
  std::string units = "m";
  double metres_per_unit = 1;
  RunSourceSpec poses;  ///< file empty: a model's default pose (with `model`)
  std::optional<ModelSourceSpec> model;
  std::optional<std::filesystem::path> sled;
  /// The occupant's segment geometry; no segments when the scene has no `occupant` (a run of
  /// points or objects only).
  OccupantSpec occupant;
  std::optional<PointsSpec> points;
  std::vector<MarkerSegmentSpec> segments_from_markers;
  std::vector<TraceSpec> traces;
  std::vector<BeltSpec> belts;
  std::vector<ForceSpec> forces;
  std::optional<ForceScaleSpec> force_scale;
  std::optional<CompareSpec> compare;
  std::optional<TilesSpec> tiles;
  std::optional<PanelSpec> panel;
  std::vector<ObjectSpec> objects;
  std::optional<Seat2Spec> seat2;
  ViewSpec view;
  CameraSpec camera;
  OutputSpec output;
  OverlaySpec overlay;
  /// What reading the scene noticed (a model's geometry files not found, ...).
  std::vector<std::string> warnings;
};

SceneSpec LoadScene(const std::filesystem::path& path);
/// The scene `crashreel render MODEL.osim --motion MOTION` stands for: the model's bodies as
/// the occupant, its ground meshes as objects, the motion as poses (none: the default pose),
/// and every other setting at its default (io/opensim_scene.cpp).
SceneSpec SceneOfModel(const std::filesystem::path& model,
                       const std::optional<std::filesystem::path>& motion);
/// The scene `crashreel render MODEL.k --motion BINOUT --units L-T-M` stands for: the deck's
/// parts moved by the run, both in the stated units, lengths in the deck's length unit, an
/// iso camera, every other setting at its default.
SceneSpec SceneOfDeck(const std::filesystem::path& deck, const std::filesystem::path& run,
                      const LsDynaUnits& units);
/// A camera script: a YAML file holding what a scene's `camera:` holds (keys, preset, dials,
/// explicit eye...), lengths in `units` (key `units:` in the file overrides it).
CameraSpec LoadCameraScript(const std::filesystem::path& path, double metres_per_unit);
OccupantSpec LoadOccupant(const std::filesystem::path& path);

/// The camera presets that `camera.preset` accepts.
const std::vector<std::string>& CameraPresetNames();

}  // namespace crashreel
