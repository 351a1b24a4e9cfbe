#pragma once
/// @file
/// A sled run: the occupant, seat, restraint and structure ahead built from a configuration,
/// integrated with classical Runge–Kutta at a fixed step, sampled into poses (sled frame), the
/// sled's motion (ground frame) and channels (accelerations from the equations of motion,
/// lumbar load, belt and contact forces).
///
/// Why RK4 at a fixed step: the stiffest elements (the exponential bulkhead, belts, cushions
/// bottoming) have periods of a few milliseconds, so 0.1 ms resolves them with ωh < 0.05 where
/// RK4's error is tiny; a fixed step gives the 10 kHz channels directly, makes runs
/// bit-reproducible, and the energy/step-halving checks meaningful. Semi-implicit Euler would
/// be cheaper per step but only first-order: energy would wander by far more than 1e-6.

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sim/dynamics/model.hpp"
#include "sim/kinematics/run.hpp"

namespace crashreel::dynamics {

/// Segment poses in the sled frame: lower-torso centre (x, z, m) and every segment's absolute
/// pitch (rad) by name. The default is assets/postures/seated.csv (checked by a test).
struct Posture {
  Eigen::Vector2d root = Eigen::Vector2d::Zero();
  std::map<std::string, double> pitch;
};
Posture DefaultSeatedPosture();

enum class Restraint { kNone, kLap, kLapShoulder };
enum class FrontKind { kNone, kSeatBack, kBulkhead };

struct CushionConfig {
  ForceLaw law;
  Damping damping;
  double friction = 0.4;
};

/// An energy-absorbing seat, the seed's two-degree-of-freedom seat: the bucket (the pan and
/// back surfaces, and the belts' anchors, as MIL-S-58095A 3.11.7 attaches the restraint to the
/// stroking part) strokes along `direction` against a force–stroke law until the stroke limit
/// (beyond it a stiff stop: bottoming), and turns about `pivot` against a rotational stiffness
/// (0: no rotation). The stroke is a plastic process: the absorber's force resists motion both
/// ways, regularised below `rate` (5 cm/s; strokes are metres per second).
struct EnergyAbsorberConfig {
  bool enabled = false;
  Eigen::Vector2d direction = Eigen::Vector2d::UnitY();  ///< unit, sled frame (x, z): down
  std::vector<double> stroke, force;                     ///< the law: m, N (held beyond)
  double stroke_limit = 0;                               ///< m
  double bottoming_stiffness = 2e7;                      ///< N/m beyond the limit
  double rate = 0.05;                                    ///< m/s
  double mass = 0;                                       ///< the stroking bucket, kg
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();      ///< its mass centre, sled frame, m
  double inertia = 0;                                    ///< about it, kg·m²
  Eigen::Vector2d pivot = Eigen::Vector2d::Zero();       ///< sled frame, m
  double rotational_stiffness = 0;                       ///< N·m/rad
  double rotational_damping = 0;                         ///< N·m·s/rad
};

/// A seat back hinged at its base that breaks over forward against a breakover torque
/// (constant through the fold, regularised below `rate`), up to the fold limit (beyond it a
/// stiff stop), and never rearward of upright (a stiff stop at zero).
struct BreakoverConfig {
  bool enabled = false;
  double torque = 0;                                 ///< N·m
  double fold_limit = 60 * kDegToRad;                ///< rad forward
  double stop_stiffness = 2e5;                       ///< N·m/rad, at both stops
  double rate = 0.05;                                ///< rad/s
  double mass = 0;                                   ///< the back, kg
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< its mass centre, this seat's frame, m
  double inertia = 0;                                ///< about it, kg·m²
};

struct SimulationConfig {
  SledMotion sled;
  double duration = 0.2;          ///< s
  double step = 1e-4;             ///< s
  double output_interval = 1e-3;  ///< poses, s
  double settle = 0.3;            ///< s of 1 g settling into the seat before t = 0
  ModelOptions::Frame frame = ModelOptions::Frame::kSledFrame;
  double gravity = kStandardGravity;
  Posture posture = DefaultSeatedPosture();
  /// The occupant's segments (mass, inertia, joints, joint resistance, contact ellipses);
  /// default Gebod50thMale(). The names and tree must stay those of the 12 segments.
  std::vector<SegmentData> occupant;
  std::string occupant_name = "gebod-50th-male";  ///< what `occupant` is, for the summary

  CushionConfig pan, back, floor;
  Restraint restraint = Restraint::kLap;
  Eigen::Vector2d lap_anchor{-1.0 * kInch, -12.5 * kInch};       ///< sled frame
  Eigen::Vector2d shoulder_anchor{-7.0 * kInch, -42.0 * kInch};  ///< sled frame
  ForceLaw lap_law, shoulder_law;
  Damping belt_damping;
  double belt_slack = 0;  ///< m

  EnergyAbsorberConfig absorber;   ///< this seat's
  BreakoverConfig back_breakover;  ///< this seat's back

  FrontKind front = FrontKind::kSeatBack;
  double row_pitch = 35 * kInch;  ///< m, from this seat's origin to the structure ahead
  /// The structure ahead's contact, and per segment group where it differs: the head (skull),
  /// the chest (thorax), the arms (upper arms, forearms), the legs (thighs, shanks, feet).
  CushionConfig front_contact;
  std::optional<CushionConfig> front_head, front_chest, front_arms, front_legs;
  BreakoverConfig ahead_breakover;  ///< the seat ahead's back (a seat row ahead only)
  CushionConfig knee_contact;       ///< head and chest against the knees and thighs

  SimulationConfig();
};

/// Surfaces (pan, back, floor, structure ahead), contact pairs and belts in the sled frame.
Environment BuildEnvironment(const SimulationConfig& config,
                             const std::vector<SegmentData>& segments);

/// Whether a surface of BuildEnvironment is the structure ahead (the seat back or bulkhead a
/// head strike is counted on).
bool IsStructureAhead(const std::string& surface);

/// The occupant's contacts with the structure ahead that are already loaded in the requested
/// posture (a row pitch too short for the seated occupant), as "segment ellipse" and depth (m).
std::vector<std::pair<std::string, double>> OverlapsAhead(const SimulationConfig& config);

/// Generalised coordinates of a sled-frame posture.
VectorQ PostureCoordinates(const Posture& posture, const std::vector<SegmentData>& segments);

struct HicResult {
  double value = 0;
  double t1 = 0, t2 = 0;  ///< s
};
/// HIC of a uniformly or non-uniformly sampled resultant (g) over windows up to `window` s,
/// integrating the piecewise-linear signal exactly between samples (trapezoid prefix sums);
/// t1 and t2 range over the samples (no interior refinement). Interim: sim/injury replaces it.
HicResult SimpleHic(const std::vector<double>& t, const std::vector<double>& a_g, double window);

struct HeadContact {
  bool happened = false;
  std::string with;  ///< surface or sphere-contact name
  double time = 0;   ///< s, first contact
  double speed = 0;  ///< m/s, head centre relative to the sled at first contact
  double end = 0;    ///< s, last instant in contact
};

struct RunResult {
  std::string occupant;  ///< the occupant's name (SimulationConfig::occupant_name)
  std::vector<std::string> segment_names;
  std::vector<double> lateral;  ///< y of each segment centre, m
  std::vector<double> pose_times;
  std::vector<std::vector<Eigen::Vector2d>> pose_position;  ///< [sample][segment], sled frame
  std::vector<std::vector<double>> pose_pitch;              ///< [sample][segment], rad
  std::vector<double> sled_position;                        ///< ground x at pose_times, m
  /// The seat structure's moving bodies (seat_pan, seat_back, seat_ahead_back...) and, at
  /// pose_times, where each body's frame (the sled frame at rest) is in the sled frame.
  std::vector<std::string> structure_names;
  std::vector<std::vector<StructurePose>> structure_pose;
  double sled_pitch = 0;
  /// 10 kHz signals in SI with crashreel's channel names (sim/kinematics/run.hpp): head_ax,
  /// head_az, head_ar (and chest_, pelvis_) accelerations of the segment in its own axes;
  /// lumbar_fx, lumbar_fz (SAE J211: compression negative) and lumbar_compression; lap_belt and
  /// torso_strap (the shoulder belt) tensions; each contact's <surface>_<segment>_<ellipse>_force
  /// and _deflection, and, for a contact that touched, its point of action _px, _pz and its
  /// normal force's components _fx, _fz (sled frame: Evaluation::contact_sled_point and
  /// contact_normal) and the dent's ends _dent_lo, _dent_hi (Evaluation::contact_dent_lo);
  /// head_knee_..._force and _deflection.
  std::shared_ptr<const TimeBase> channel_time;
  std::vector<Channel> channels;
  // Summary.
  double energy_error = 0;  ///< |energy-balance residual| max over the run / peak KE
  /// s, the first step whose state is not finite (the run stops there); −1: none. A
  /// non-finite state after settling is reported at 0.
  double diverged_at = -1;
  double peak_kinetic_energy = 0;
  double head_excursion = 0;  ///< max forward travel of the head centre in the sled frame, m
  /// The head's first contact with the structure ahead (the seat back or bulkhead: a head
  /// strike in the sense of 25.562(c)(5)) and, separately, with the occupant's own knees.
  HeadContact head_strike, head_knee;
  const Channel* Find(const std::string& name) const;
};

/// The run as the rest of crashreel sees it: segment poses in the sled frame (planar: the
/// segments' lateral offsets as y, pitch as phi2), and a track per moving seat body (its frame,
/// the sled frame at rest, in the sled frame), the sled frame's track in the ground frame
/// (along ground +x, pitched by the sled pitch), the channels, and the events head_strike and
/// head_knee_contact (first to last contact, impact speed as the magnitude).
Run ToRun(const RunResult& result, const std::string& title);

/// Runs the configuration; `progress(fraction)` is called now and then.
RunResult Simulate(const SimulationConfig& config,
                   const std::function<void(double)>& progress = nullptr);

/// The model as Simulate builds it (for tests): settled state at t = 0.
struct PreparedRun {
  OccupantModel model;
  VectorQ q, qd;
};
PreparedRun Prepare(const SimulationConfig& config);

/// One classical RK4 step of q, q̇ and the two work integrals (dissipated, external).
struct IntegratorState {
  double t = 0;
  VectorQ q = VectorQ::Zero(), qd = VectorQ::Zero();
  double work_dissipative = 0, work_external = 0;
};
void StepRk4(const OccupantModel& model, double h, IntegratorState* s);

}  // namespace crashreel::dynamics
