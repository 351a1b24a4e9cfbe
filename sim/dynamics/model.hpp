#pragma once
/// @file
/// The planar (sagittal) multibody occupant on a sled.
///
/// Generalised coordinates (n = 16): q0, q1 = lower-torso mass centre x, z; q2 = lower-torso
/// pitch; then one relative pitch per joint, in segment order (lumbar, lower neck, head pivot,
/// right hip, knee, shoulder, elbow, left hip, knee, shoulder, elbow); q14, q15 = the lumbar
/// column's top node displaced along the column's base frame (forward, up): with the column
/// (spine.hpp) the thorax has three degrees of freedom relative to the pelvis, its rotation
/// (q3) and the column's shear and axial give. Pitch is the rotation about y (SAE: x forward,
/// z down), positive nose up, i.e. swinging a hanging segment's lower end forward. The
/// equations of motion M(q) q̈ = Q(t, q, q̇) − h(q, q̇) are assembled from the segments'
/// mass-centre Jacobians (M = Σ m Jᵀ J + I_yy wᵀ w, h from the centripetal and Coriolis terms)
/// and solved by LDLT.
///
/// Two formulations of the pulse, one code path: `kSledFrame` integrates motion relative to the
/// sled with the pseudo-force −m a_sled on every segment (the default); `kGroundFrame`
/// integrates absolute motion with the seat surfaces and belt anchors moving with the sled.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sim/dynamics/occupant.hpp"
#include "sim/dynamics/pulse.hpp"

namespace crashreel::dynamics {

inline constexpr int kOccupantDofs = 16;
inline constexpr int kLumbarShear = 14;  ///< the column top's forward displacement, m
inline constexpr int kLumbarAxial = 15;  ///< the column top's displacement along it (up), m
/// The seat structure's coordinates follow the occupant's: one per StructureBody, in order
/// (unused ones are locked at zero).
inline constexpr int kStructureBase = kOccupantDofs;
inline constexpr int kStructureDofs = 4;
inline constexpr int kDofs = kOccupantDofs + kStructureDofs;
using VectorQ = Eigen::Matrix<double, kDofs, 1>;

/// Force of a deflection δ ≥ 0 (m -> N): k1 δ + k2 δ² + k3 δ³, or the seed's exponential
/// A (e^{Bδ} − 1) (with the damping C = C0 e^{Bδ} that C = 2kα implies), or a measured
/// force–deflection table (the form SOM-LA/TA, ATB and MADYMO take cushion and webbing data
/// in): linear from the origin through the points, and on beyond the last with the last
/// segment's slope. The table's deflections increase and its forces do not fall (the reader
/// refuses others), so the force never falls either.
struct ForceLaw {
  enum class Kind { kPolynomial, kExponential, kTable };
  Kind kind = Kind::kPolynomial;
  double k1 = 0, k2 = 0, k3 = 0;         ///< N/m, N/m², N/m³
  double A = 0, B = 0;                   ///< N, 1/m
  std::vector<double> table_x, table_f;  ///< m, N: the points after the origin
  double Force(double d) const;
  double Energy(double d) const;  ///< ∫0^d Force
};

/// Dissipation of a compliant element: on unloading the elastic force is reduced by the
/// fraction `hysteresis` (1 − e² for a restitution e; ATB's energy-dissipation coefficient),
/// plus viscous damping c(δ) δ̇ (c = c0, or c0 e^{Bδ} for the exponential law).
struct Damping {
  double hysteresis = 0;  ///< 0..1
  double viscous = 0;     ///< N·s/m (c0)
};

/// The law of a seat structure's coordinate (a stroke, m, or a rotation, rad): a rate-
/// independent resistance that follows the coordinate (an energy absorber's force–stroke law,
/// a breakover torque), regularised as Coulomb friction below `rate`; an elastic spring about
/// zero (the seat's rotational stiffness), viscous damping, and stiff linear stops beyond the
/// travel [low, high] (the stroke limit, the fold limit). Forces in N, torques in N·m.
struct StructureLaw {
  std::vector<double> level_x,
      level;           ///< the resistance's table, linear between points, held beyond
  double rate = 0.05;  ///< m/s or rad/s
  double stiffness = 0;
  double viscous = 0;
  double low = -1e9, high = 1e9;
  double stop_stiffness = 0;
  double Level(double x) const;
};

/// A rigid part of the seat structure moving relative to the sled on one coordinate: a slider
/// (an energy-absorbing seat's carriage stroking along `axis`) or a hinge (a seat bucket's
/// rotation, a seat back breaking over about its base). Positions in the sled frame at rest
/// (all coordinates zero); a body's frame is the sled frame at rest, so the geometry drawn in
/// the sled frame moves with its pose.
struct StructureBody {
  enum class Joint { kSlider, kHinge };
  std::string name;  ///< e.g. "seat_pan", "seat_back", "seat_ahead_back": the Run's track
  int parent = -1;   ///< an earlier body, −1 for the sled
  Joint joint = Joint::kHinge;
  Eigen::Vector2d axis = Eigen::Vector2d::UnitY();  ///< slider: unit direction (x, z)
  Eigen::Vector2d pivot = Eigen::Vector2d::Zero();  ///< hinge: the axis, (x, z), m
  /// Hinge: +1 when the coordinate is the body's pitch (nose up), −1 when it is its opposite
  /// (a seat back folding forward).
  double sense = 1;
  double mass = 0;                                   ///< kg
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< mass centre, m
  double inertia = 0;                                ///< about the mass centre, kg·m²
  StructureLaw law;
};

/// A flat face of the sled (sled frame, x-z), the occupant on the side of `normal`: the front
/// of a solid that fills everything behind it between `s_min` and `s_max` along its tangent
/// (a seat back's shell with its top and bottom edges, a pan with its front edge, a floor).
struct Surface {
  std::string name;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();    ///< (x, z), m
  Eigen::Vector2d tangent = Eigen::Vector2d::UnitX();  ///< unit; normal = its turn towards −z
  Eigen::Vector2d normal = -Eigen::Vector2d::UnitY();  ///< unit, out of the surface
  double s_min = -1e9, s_max = 1e9;                    ///< extent along the tangent, m
  ForceLaw law;
  Damping damping;
  double friction = 0;  ///< Coulomb coefficient, regularised below `slip_speed`
  int body = -1;        ///< the StructureBody it belongs to, −1 for the sled
};

/// How deep an ellipse (centre, axes rotation r_el, semi-axes a and c; sled frame) is in a
/// surface's solid: its penetration depth, the shortest push that separates them (the distance
/// from the centre to the boundary of the solid grown by the ellipse, a C¹ curve of the face,
/// the end faces and arcs round the corners, so the depth is continuous and the potential
/// E(depth) smooth). The force on the segment acts along `push` at `point`, the ellipse's
/// boundary point there (its material point). depth <= 0: apart.
struct SolidTouch {
  double depth = 0;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Vector2d push = Eigen::Vector2d::Zero();
};
SolidTouch SolidContact(const Surface& sf, const Eigen::Vector2d& centre,
                        const Eigen::Matrix2d& r_el, double a, double c);

/// A segment's contact ellipse against a surface.
struct PlaneContact {
  int surface = 0;
  int segment = 0;
  int ellipse = 0;
};

/// A segment against a sphere on another segment, e.g. the head against a knee, in the plane
/// with the lateral offset between them: b's sphere (radius r_b) at lateral distance y from
/// a's centre touches a (fore-aft radius r_a, half-width w_a) when the in-plane distance of the
/// centres is below reach = (r_a + r_b) √(1 − (y / (w_a + r_b))²), the section at y of a grown
/// by b's radius, and never when y ≥ w_a + r_b (the knee passes beside the head). The depth is
/// reach − distance; the force acts along the line of centres, applied at the centres (the two
/// knees' lateral components cancel).
struct SphereContact {
  std::string name;
  int segment_a = 0, segment_b = 0;
  Eigen::Vector3d centre_a = Eigen::Vector3d::Zero(), centre_b = Eigen::Vector3d::Zero();
  double radius_a = 0, radius_b = 0;
  double width_a = 0;  ///< a's lateral semi-axis; 0: the lateral offset is not considered
  ForceLaw law;
  Damping damping;
};

/// A strap from an anchor on the sled to a point of a segment: tension only, T(e) for an
/// elongation e = L − L0 > 0. Both halves of a lap belt are one planar strap.
struct Belt {
  std::string name;
  Eigen::Vector2d anchor = Eigen::Vector2d::Zero();  ///< sled frame (x, z), m
  int segment = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< segment frame, m
  double rest_length = 0;                           ///< m
  ForceLaw law;
  Damping damping;
  int body = -1;  ///< the StructureBody the anchor is on (a stroking seat's), −1 for the sled
};

struct Environment {
  std::vector<Surface> surfaces;
  std::vector<PlaneContact> contacts;
  std::vector<SphereContact> sphere_contacts;
  std::vector<Belt> belts;
  std::vector<StructureBody> bodies;  ///< at most kStructureDofs, parents first
};

/// Where a structure body is: its frame (the sled frame at rest) in the sled frame, and its
/// velocity; points of the body at rest coordinates r map to origin + R(pitch) (r − reference).
struct StructurePose {
  double pitch = 0, rate = 0;  ///< rad, rad/s
  Eigen::Vector2d origin = Eigen::Vector2d::Zero(), reference = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  ///< of `origin`
  Eigen::Vector2d bias = Eigen::Vector2d::Zero();      ///< its acceleration at zero z̈
  Eigen::Vector2d Point(const Eigen::Vector2d& rest) const;
  /// The body frame's position: where the sled frame's origin goes.
  Eigen::Vector2d Translation() const { return Point(Eigen::Vector2d::Zero()); }
};

struct ModelOptions {
  enum class Frame { kSledFrame, kGroundFrame };
  Frame frame = Frame::kSledFrame;
  SledMotion sled;
  double gravity = kStandardGravity;  ///< m/s², acting along ground +z
  bool contacts = true;               ///< surfaces, sphere contacts and belts
  bool lock_structure = false;        ///< hold the seat structure at zero (while settling)
  bool dissipation = true;            ///< hysteresis, viscous damping, friction
  /// Friction regularisation, m/s: below it friction is viscous, so a loaded contact creeps at
  /// a rate proportional to it (0.01 let the settled occupant's head drift 1.8 deg in 200 ms;
  /// smaller costs RK4 stability at 0.1 ms on the feet: μN/v over a foot's mass times h).
  double slip_speed = 0.003;
  /// The friction's steepest viscous slope near zero slip, N·s/m: the regularisation speed is
  /// at least μN over it. 1e4, what the slip speed gives a foot on the floor: its c h/m is 1
  /// at 0.1 ms, inside RK4's stability (2.8). Without it the head's contact on the seat ahead
  /// (2250 N of friction at 0.003 m/s, on a 4 kg head) went unstable where the head came to a
  /// stop on the edge.
  double friction_viscosity = 1e4;
  /// Hysteresis blends in over this unloading rate, m/s. 5 cm/s: impacts are metres per
  /// second, and a sharper switch (2 mm/s was tried) costs RK4 its order at every rebound:
  /// halving the step then moved the HIC of a head-knee impact by 2-6 %, now 0.2 %.
  double unloading_speed = 0.05;
  /// Joint friction (JointResistance::friction) is viscous below this rate, rad/s: a joint
  /// loaded below its friction creeps at a rate proportional to it. 0.005 rad/s: the seated
  /// dummy's limbs creep less than 0.3 deg while settling; RK4 at 0.1 ms stays stable down to
  /// about 0.001 rad/s (friction / rate over the forearm's inertia about the elbow, times h).
  double joint_friction_rate = 0.005;
  /// Mass-proportional damping −α M q̇ (1/s), for settling to rest (dynamic relaxation): every
  /// mode decays at α/2 whatever its frequency. 0 in a run.
  double relaxation = 0;
};

/// Lumbar load-cell loads, N and N·m: tension and flexion positive.
struct LumbarCell {
  double fx = 0, fz = 0, my = 0;
};

/// What one evaluation of the equations of motion gives besides q̈.
struct Evaluation {
  VectorQ qdd = VectorQ::Zero();
  VectorQ generalised_force = VectorQ::Zero();  ///< Q − h: M q̈ equals it
  double power_dissipative = 0;  ///< non-conservative power of the internal/contact forces, W
  double power_external = 0;     ///< power of the pseudo-force (sled-frame formulation), W
  std::vector<Eigen::Vector2d> position, velocity, acceleration;  ///< segment centres
  std::vector<double> angle, rate;                                ///< segment pitch, rad
  std::vector<Eigen::Vector2d> external_force;  ///< per segment: gravity, pseudo, contact, belt
  std::vector<double> contact_force, contact_deflection, contact_friction;  ///< per contact
  std::vector<double> contact_rate;  ///< deflection rate (approach speed), m/s
  std::vector<double> sphere_force, sphere_deflection;
  /// Where each surface contact's force acts on the segment and the force itself (on the
  /// segment, formulation frame); each sphere contact's force on segment a.
  std::vector<Eigen::Vector2d> contact_point, contact_vector, sphere_vector;
  /// Each surface contact in the sled frame as its law used it: the point of action (the
  /// ellipse's boundary point, SolidTouch::point) and the direction of the normal force on the
  /// segment (SolidTouch::push, unit); zero while apart.
  std::vector<Eigen::Vector2d> contact_sled_point, contact_normal;
  /// Each surface contact's dent: where the line square to the push at the depth's far end (the
  /// undeformed face there) enters and leaves the ellipse, within the face's extent (a dent ends
  /// where the struck face does), as signed distances along (−push.z, push.x) from the point of
  /// action, m; lo <= 0 <= hi. Zero while apart.
  std::vector<double> contact_dent_lo, contact_dent_hi;
  std::vector<double> belt_force, belt_elongation;
  SpineLoads spine;                              ///< the lumbar column (when the occupant has one)
  double time = 0;                               ///< s
  std::vector<StructurePose> structure;          ///< per structure body
  std::vector<double> structure_coordinate;      ///< per body, m or rad
  std::vector<double> structure_force;           ///< per body, its law's force or torque, N or N·m
  std::vector<Eigen::Vector2d> structure_accel;  ///< per body, its mass centre's, sled frame
  std::vector<double> joint_torque;  ///< per segment, the joint law's torque on its child, N·m
};

class OccupantModel {
 public:
  OccupantModel(std::vector<SegmentData> segments, Environment environment, ModelOptions options);

  const std::vector<SegmentData>& segments() const { return segments_; }
  const Environment& environment() const { return environment_; }
  const ModelOptions& options() const { return options_; }
  int SegmentIndex(const std::string& name) const;  ///< −1 when unknown
  /// Index of the generalised coordinate of a segment's joint (2 for the root's pitch).
  static int Coordinate(int segment) { return segment == 0 ? 2 : segment + 2; }

  /// The joints' neutral (zero-torque) relative angles, rad; the seated posture by default.
  void SetNeutral(const VectorQ& q);
  /// Constant joint torques (N·m, on the joint coordinates; the root's entries are ignored):
  /// the tone that holds the seated posture against gravity, as an ATD's joints are set to
  /// just hold a limb at 1 g. Conservative, with potential −τ·q.
  void SetHold(const VectorQ& tau);
  const VectorQ& hold() const { return hold_; }
  const VectorQ& neutral() const { return neutral_; }
  /// Rest lengths of the belts so that they are just taut (plus `slack`, m) in posture q.
  void FitBelts(const VectorQ& q, double slack);

  /// q̈ and the outputs at (t, q, q̇) in the formulation's frame.
  void Evaluate(double t, const VectorQ& q, const VectorQ& qd, Evaluation* out) const;

  double KineticEnergy(const VectorQ& q, const VectorQ& qd) const;
  /// Gravity plus elastic energy of joints, contacts and belts (sled-frame formulation).
  double PotentialEnergy(const VectorQ& q) const;
  Eigen::Vector2d LinearMomentum(const VectorQ& q, const VectorQ& qd) const;
  /// About the computation frame's origin, about +y.
  double AngularMomentum(const VectorQ& q, const VectorQ& qd) const;
  double TotalMass() const;

  /// Sled-frame segment centres and pitches from a formulation-frame q at time t.
  void SledFramePlacement(double t, const VectorQ& q, std::vector<Eigen::Vector2d>* position,
                          std::vector<double>* angle) const;
  /// The structure bodies' poses in the sled frame (z from q).
  std::vector<StructurePose> StructurePlacement(const VectorQ& q, const VectorQ& qd) const;
  /// Lateral (y) position of each segment centre, m (constant in the planar model).
  const std::vector<double>& lateral() const { return lateral_; }
  /// Each sphere contact's reach (the in-plane distance of centres below which it touches, with
  /// the lateral offset accounted for; 0: never), m.
  const std::vector<double>& sphere_reach() const { return sphere_reach_; }

  /// The force the lower torso exerts on the upper torso at the lumbar joint (formulation
  /// frame, N) from an evaluation.
  Eigen::Vector2d LumbarForce(const Evaluation& e) const;
  /// The lumbar load cell (SAE J211: the loads of the pelvis on everything above it) from an
  /// evaluation: in the column's base axes (x forward, z down along its first element) and
  /// about its bottom node, or the pin's reaction in the pelvis's axes and its torque.
  LumbarCell LumbarLoadCell(const Evaluation& e) const;
  /// The lumbar column's base frame in the pelvis frame: the rotation from the column's (f, u)
  /// axes to the pelvis's (x, z) ((f, u) maps to (x, −z) turned by the base's pitch) and the
  /// bottom node; empty when the occupant has no column.
  bool HasColumn() const { return !column_.empty(); }
  Eigen::Matrix2d ColumnAxes() const { return column_axes_; }
  Eigen::Vector2d ColumnBase() const { return column_base_; }
  /// The column's state in posture q.
  SpineLoads Column(const VectorQ& q) const;

 private:
  struct Frame2 {
    Eigen::Matrix2d r = Eigen::Matrix2d::Identity();  // sled -> formulation frame
    Eigen::Vector2d p = Eigen::Vector2d::Zero(), v = Eigen::Vector2d::Zero();
    Eigen::Vector2d gravity = Eigen::Vector2d::Zero(), pseudo = Eigen::Vector2d::Zero();
    // Per unit mass on the seat structure, sled frame: gravity and the pulse's pseudo-force.
    Eigen::Vector2d structure_load = Eigen::Vector2d::Zero();
    Eigen::Vector2d structure_pseudo = Eigen::Vector2d::Zero();
  };
  Frame2 SledFrame(double t) const;
  struct Kin;
  void Kinematics(const VectorQ& q, const VectorQ& qd, Kin* k) const;
  double JointTorque(int segment, double angle, double rate, double* conservative) const;

  std::vector<SegmentData> segments_;
  Environment environment_;
  ModelOptions options_;
  std::vector<int> parent_;
  std::vector<std::vector<int>> path_;      // coordinates that move each segment
  std::vector<std::vector<int>> rot_path_;  // those of them that rotate it
  std::vector<std::vector<int>> moved_;     // the root's translations and the path
  std::vector<Eigen::Vector2d> jp_, jc_;    // joint in parent / child, (x, z)
  std::vector<double> lateral_;
  std::vector<double> sphere_reach_;
  std::vector<bool> above_lumbar_;
  int lumbar_ = -1;  // the upper torso
  SpineColumn column_;
  Eigen::Matrix2d column_axes_ = Eigen::Matrix2d::Identity();  // (f, u) -> pelvis (x, z)
  Eigen::Vector2d column_base_ = Eigen::Vector2d::Zero();      // pelvis frame
  // The last column solution, Newton's start for the next (a cache: a model is evaluated by
  // one thread at a time).
  mutable SpineState column_state_;
  void PlaceColumn();
  VectorQ neutral_ = VectorQ::Zero();
  VectorQ hold_ = VectorQ::Zero();
  double stop_time_ = 0;
};

/// The 2-D rotation of a pitch θ acting on (x, z): the x-z block of Ry(θ).
Eigen::Matrix2d PitchMatrix(double theta);

}  // namespace crashreel::dynamics
