#pragma once
/// @file
/// The planar (sagittal) multibody occupant on a sled.
///
/// Generalised coordinates (n = 14): q0, q1 = lower-torso mass centre x, z; q2 = lower-torso
/// pitch; then one relative pitch per joint, in segment order (lumbar, lower neck, head pivot,
/// right hip, knee, shoulder, elbow, left hip, knee, shoulder, elbow). Pitch is the rotation
/// about y (SAE: x forward, z down), positive nose up, i.e. swinging a hanging segment's lower
/// end forward. The equations of motion M(q) q̈ = Q(t, q, q̇) − h(q, q̇) are assembled from
/// the segments' mass-centre Jacobians (M = Σ m Jᵀ J + I_yy wᵀ w, h from the centripetal terms)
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

inline constexpr int kDofs = 14;
using VectorQ = Eigen::Matrix<double, kDofs, 1>;

/// Force of a deflection δ ≥ 0 (m -> N): k1 δ + k2 δ² + k3 δ³, or the seed's exponential
/// A (e^{Bδ} − 1) (with the damping C = C0 e^{Bδ} that C = 2kα implies).
struct ForceLaw {
  enum class Kind { kPolynomial, kExponential };
  Kind kind = Kind::kPolynomial;
  double k1 = 0, k2 = 0, k3 = 0;  ///< N/m, N/m², N/m³
  double A = 0, B = 0;            ///< N, 1/m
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

/// Two spheres (circles in the plane) on two segments, e.g. the head against a knee. The force
/// acts along the line of centres, so it is applied at the centres.
struct SphereContact {
  std::string name;
  int segment_a = 0, segment_b = 0;
  Eigen::Vector3d centre_a = Eigen::Vector3d::Zero(), centre_b = Eigen::Vector3d::Zero();
  double radius_a = 0, radius_b = 0;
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
};

struct Environment {
  std::vector<Surface> surfaces;
  std::vector<PlaneContact> contacts;
  std::vector<SphereContact> sphere_contacts;
  std::vector<Belt> belts;
};

struct ModelOptions {
  enum class Frame { kSledFrame, kGroundFrame };
  Frame frame = Frame::kSledFrame;
  SledMotion sled;
  double gravity = kStandardGravity;  ///< m/s², acting along ground +z
  bool contacts = true;               ///< surfaces, sphere contacts and belts
  bool dissipation = true;            ///< hysteresis, viscous damping, friction
  /// Friction regularisation, m/s: below it friction is viscous, so a loaded contact creeps at
  /// a rate proportional to it (0.01 let the settled occupant's head drift 1.8 deg in 200 ms;
  /// smaller costs RK4 stability at 0.1 ms on the feet: μN/v over a foot's mass times h).
  double slip_speed = 0.003;
  /// Hysteresis blends in over this unloading rate, m/s. 5 cm/s: impacts are metres per
  /// second, and a sharper switch (2 mm/s was tried) costs RK4 its order at every rebound:
  /// halving the step then moved the HIC of a head-knee impact by 2-6 %, now 0.2 %.
  double unloading_speed = 0.05;
  /// Mass-proportional damping −α M q̇ (1/s), for settling to rest (dynamic relaxation): every
  /// mode decays at α/2 whatever its frequency. 0 in a run.
  double relaxation = 0;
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
  std::vector<double> belt_force, belt_elongation;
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
  /// Lateral (y) position of each segment centre, m (constant in the planar model).
  const std::vector<double>& lateral() const { return lateral_; }

  /// The force the lower torso exerts on the upper torso at the lumbar joint (formulation
  /// frame, N) from an evaluation.
  Eigen::Vector2d LumbarForce(const Evaluation& e) const;

 private:
  struct Frame2 {
    Eigen::Matrix2d r = Eigen::Matrix2d::Identity();  // sled -> formulation frame
    Eigen::Vector2d p = Eigen::Vector2d::Zero(), v = Eigen::Vector2d::Zero();
    Eigen::Vector2d gravity = Eigen::Vector2d::Zero(), pseudo = Eigen::Vector2d::Zero();
  };
  Frame2 SledFrame(double t) const;
  struct Kin;
  void Kinematics(const VectorQ& q, const VectorQ& qd, Kin* k) const;
  double JointTorque(int segment, double angle, double rate, double* conservative) const;

  std::vector<SegmentData> segments_;
  Environment environment_;
  ModelOptions options_;
  std::vector<int> parent_;
  std::vector<std::vector<int>> path_;    // coordinates that rotate each segment
  std::vector<Eigen::Vector2d> jp_, jc_;  // joint in parent / child, (x, z)
  std::vector<double> lateral_;
  std::vector<bool> above_lumbar_;
  VectorQ neutral_ = VectorQ::Zero();
  VectorQ hold_ = VectorQ::Zero();
  double stop_time_ = 0;
};

/// The 2-D rotation of a pitch θ acting on (x, z): the x-z block of Ry(θ).
Eigen::Matrix2d PitchMatrix(double theta);

}  // namespace crashreel::dynamics
