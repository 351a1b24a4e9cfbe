#include "sim/dynamics/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "sim/kinematics/error.hpp"

namespace crashreel::dynamics {

using Eigen::Vector2d;

namespace {

constexpr double kLbPerIn = kPoundForce / kInch;
constexpr double kLbPerIn3 = kPoundForce / (kInch * kInch * kInch);
constexpr double kLbSPerIn = kPoundForce / kInch;

ForceLaw Polynomial(double k1_lb_in, double k3_lb_in3) {
  ForceLaw law;
  law.k1 = k1_lb_in * kLbPerIn;
  law.k3 = k3_lb_in3 * kLbPerIn3;
  return law;
}

CushionConfig Cushion(double k1_lb_in, double k3_lb_in3, double restitution, double c_lb_s_in,
                      double friction) {
  CushionConfig c;
  c.law = Polynomial(k1_lb_in, k3_lb_in3);
  c.damping.hysteresis = 1 - restitution * restitution;
  c.damping.viscous = c_lb_s_in * kLbSPerIn;
  c.friction = friction;
  return c;
}

Vector2d In(double x, double z) { return Vector2d(x, z) * kInch; }
Vector2d Dir(double deg_from_x) {
  // A unit vector of the x-z plane turned by a pitch from +x (nose up: towards −z).
  return PitchMatrix(deg_from_x * kDegToRad) * Vector2d::UnitX();
}

}  // namespace

Posture DefaultSeatedPosture() {
  Posture p;
  p.root = In(3.7066, -20.9491);
  p.pitch = {{"lower_torso", 20 * kDegToRad},
             {"upper_torso", 8 * kDegToRad},
             {"neck", -6 * kDegToRad},
             {"head", -22 * kDegToRad},
             {"right_thigh", 94.0218 * kDegToRad},
             {"left_thigh", 94.0218 * kDegToRad},
             {"right_lower_leg", 12.4964 * kDegToRad},
             {"left_lower_leg", 12.4964 * kDegToRad},
             {"right_upper_arm", 12 * kDegToRad},
             {"left_upper_arm", 12 * kDegToRad},
             {"right_forearm", 62 * kDegToRad},
             {"left_forearm", 62 * kDegToRad}};
  return p;
}

SimulationConfig::SimulationConfig() {
  occupant = Gebod50thMale();
  // The seat's, floor's, belts' and structure's laws below have no published source: the
  // reference sheets give none for these seats and belts (the seed's cushion and belt tables
  // are not reproduced in validation.md). They were set when the model was first written
  // (e2f2159), not fitted to any case, and the validation cases use them unchanged (README,
  // Validation, "Assumed").
  pan = Cushion(160, 200, 0.4, 0.2, 0.4);
  back = Cushion(60, 100, 0.4, 0.2, 0.3);
  floor = Cushion(500, 500, 0.4, 0.5, 0.6);
  lap_law = Polynomial(1500, 0);
  shoulder_law = Polynomial(800, 0);
  belt_damping.hysteresis = 0.5;
  belt_damping.viscous = 1.0 * kLbSPerIn;
  front_contact = Cushion(150, 50, 0.6, 0.2, 0.3);
  knee_contact = Cushion(200, 200, 0.6, 0.1, 0);
}

Environment BuildEnvironment(const SimulationConfig& config,
                             const std::vector<SegmentData>& segments) {
  Environment env;
  // The seat structure's moving parts (StructureBody), parents first.
  auto body = [&](StructureBody b) {
    env.bodies.push_back(std::move(b));
    return static_cast<int>(env.bodies.size()) - 1;
  };
  // The seat of tools/assetgen: the pan rises 5 deg from its rear top edge at z = −15.2 in, 19 in
  // long; the back reclines 15 deg about that edge, 26 in high, 3.5 in below it.
  const Vector2d pivot = In(0, -15.2);
  int pan_body = -1, back_body = -1;
  if (const EnergyAbsorberConfig& ea = config.absorber; ea.enabled) {
    // The carriage strokes; the bucket on it turns (when it has a rotational stiffness).
    StructureBody stroke;
    stroke.name = "seat_pan";
    stroke.joint = StructureBody::Joint::kSlider;
    stroke.axis = ea.direction.normalized();
    stroke.law.level_x = ea.stroke;
    stroke.law.level = ea.force;
    stroke.law.rate = ea.rate;
    stroke.law.low = 0;
    stroke.law.high = ea.stroke_limit;
    stroke.law.stop_stiffness = ea.bottoming_stiffness;
    if (ea.rotational_stiffness > 0) {
      stroke.name = "seat_carriage";
      const int carriage = body(stroke);
      StructureBody bucket;
      bucket.name = "seat_pan";
      bucket.parent = carriage;
      bucket.joint = StructureBody::Joint::kHinge;
      bucket.pivot = ea.pivot;
      bucket.mass = ea.mass;
      bucket.centre = ea.centre;
      bucket.inertia = ea.inertia;
      bucket.law.stiffness = ea.rotational_stiffness;
      bucket.law.viscous = ea.rotational_damping;
      pan_body = body(bucket);
    } else {
      stroke.mass = ea.mass;
      stroke.centre = ea.centre;
      stroke.inertia = ea.inertia;
      pan_body = body(stroke);
    }
    back_body = pan_body;
  }
  // A seat back breaking over about its base: forward folding is the coordinate (sense −1).
  auto breakover = [&](std::string name, int parent, const Vector2d& hinge,
                       const BreakoverConfig& b) {
    StructureBody back;
    back.name = std::move(name);
    back.parent = parent;
    back.joint = StructureBody::Joint::kHinge;
    back.pivot = hinge;
    back.sense = -1;
    back.mass = b.mass;
    back.centre = b.centre + (hinge - pivot);
    back.inertia = b.inertia;
    back.law.level = {b.torque};
    back.law.level_x = {0};
    back.law.rate = b.rate;
    back.law.low = 0;
    back.law.high = b.fold_limit;
    back.law.stop_stiffness = b.stop_stiffness;
    return body(back);
  };
  if (config.back_breakover.enabled)
    back_body = breakover("seat_back", pan_body, pivot, config.back_breakover);
  int ahead_body = -1;
  if (config.front == FrontKind::kSeatBack && config.ahead_breakover.enabled)
    ahead_body = breakover("seat_ahead_back", -1, pivot + Vector2d(config.row_pitch, 0),
                           config.ahead_breakover);

  // Directions as pitches from +x (sled frame): the tangent along which the surface's extent is
  // measured and the normal pointing to the occupant's side.
  auto surface = [&](std::string name, Vector2d origin, double tangent_pitch_deg,
                     double normal_pitch_deg, double s_min, double s_max, const CushionConfig& c,
                     int on = -1) {
    Surface s;
    s.name = std::move(name);
    s.origin = origin;
    s.tangent = Dir(tangent_pitch_deg);
    s.normal = Dir(normal_pitch_deg);
    s.s_min = s_min;
    s.s_max = s_max;
    s.law = c.law;
    s.damping = c.damping;
    s.friction = c.friction;
    s.body = on;
    env.surfaces.push_back(s);
    return static_cast<int>(env.surfaces.size()) - 1;
  };
  auto pair = [&](int surface_index, const std::string& segment, const std::string& ellipse) {
    int si = -1;
    for (std::size_t i = 0; i < segments.size(); ++i)
      if (segments[i].name == segment) si = static_cast<int>(i);
    CRASHREEL_ASSERT(si >= 0);
    const auto& ellipses = segments[si].ellipses;
    for (std::size_t e = 0; e < ellipses.size(); ++e)
      if (ellipses[e].name == ellipse) {
        env.contacts.push_back({surface_index, si, static_cast<int>(e)});
        return;
      }
    CRASHREEL_ASSERT(false && "no such ellipse");
  };
  // The pan and the back meet at the pivot: each runs on under the other (unbounded there), so
  // the junction has no edges for the pelvis to find; the pan's front and the back's top edges
  // are real.
  const int pan = surface("pan", pivot, 5, 95, -1e9, 19 * kInch, config.pan, pan_body);
  // The back's tangent points up along it, its normal forward.
  const int back = surface("back", pivot, 90 + 15, 15, -1e9, 26 * kInch, config.back, back_body);
  const int floor = surface("floor", Vector2d::Zero(), 0, 90, -1e9, 1e9, config.floor);
  for (const char* side : {"right_", "left_"}) {
    const std::string s = side;
    pair(pan, s + "thigh", "thigh");
    pair(floor, s + "lower_leg", "foot");
    pair(floor, s + "lower_leg", "shank");
  }
  pair(pan, "lower_torso", "pelvis");
  pair(back, "lower_torso", "pelvis");
  pair(back, "upper_torso", "thorax");
  pair(back, "head", "skull");
  if (config.front != FrontKind::kNone) {
    // One surface per contact law (the same face): the head, chest, arms and legs may differ.
    auto front = [&](const std::optional<CushionConfig>& law) {
      const CushionConfig& c = law ? *law : config.front_contact;
      if (config.front == FrontKind::kSeatBack) {
        // The rear face of the seat ahead's back shell (4 in behind its cushion face), facing
        // aft.
        const Vector2d origin = pivot + Vector2d(config.row_pitch, 0) + Dir(15) * (-4.0 * kInch);
        return surface("seat_ahead", origin, 90 + 15, 180 + 15, -4.5 * kInch, 26 * kInch, c,
                       ahead_body);
      }
      return surface("bulkhead", Vector2d(config.row_pitch, 0), 90, 180, 0, 48 * kInch, c);
    };
    pair(front(config.front_head), "head", "skull");
    pair(front(config.front_chest), "upper_torso", "thorax");
    const int arms = front(config.front_arms), legs = front(config.front_legs);
    for (const char* side : {"right_", "left_"}) {
      const std::string s = side;
      pair(legs, s + "thigh", "thigh");
      pair(legs, s + "lower_leg", "shank");
      // A swinging foot must not pass through a bulkhead (it passes under a seat ahead).
      if (config.front == FrontKind::kBulkhead) pair(legs, s + "lower_leg", "foot");
      pair(arms, s + "upper_arm", "upper_arm");
      pair(arms, s + "forearm", "forearm");
    }
  }
  // Segment against segment when the occupant folds over its legs: the head and the chest
  // against the knees and thighs (spheres of the contact ellipsoids' smaller semi-axes), with
  // the knees' and thighs' lateral offsets (SphereContact: the head passes between knees set
  // wider than its width plus a knee's radius).
  auto index = [&](const std::string& name) {
    for (std::size_t i = 0; i < segments.size(); ++i)
      if (segments[i].name == name) return static_cast<int>(i);
    CRASHREEL_ASSERT(false && "no such segment");
    return -1;
  };
  auto sphere = [&](std::string name, int a, const ContactEllipse& ea, int b, Eigen::Vector3d cb,
                    double rb) {
    SphereContact sc;
    sc.name = std::move(name);
    sc.segment_a = a;
    sc.segment_b = b;
    sc.centre_a = ea.centre;
    sc.radius_a = ea.a;
    sc.width_a = ea.b;
    sc.centre_b = cb;
    sc.radius_b = rb;
    sc.law = config.knee_contact.law;
    sc.damping = config.knee_contact.damping;
    env.sphere_contacts.push_back(sc);
  };
  const int head = index("head"), chest = index("upper_torso");
  const ContactEllipse& skull = segments[head].ellipses[0];
  const ContactEllipse& thorax = segments[chest].ellipses[0];
  for (const char* side : {"right", "left"}) {
    const std::string s = side;
    const int thigh = index(s + "_thigh"), leg = index(s + "_lower_leg");
    const Eigen::Vector3d knee = segments[leg].joint_in_parent;
    const double knee_radius = segments[leg].ellipses[0].a;
    const ContactEllipse& t = segments[thigh].ellipses[0];
    sphere("head_" + s + "_knee", head, skull, thigh, knee, knee_radius);
    sphere("chest_" + s + "_knee", chest, thorax, thigh, knee, knee_radius);
    sphere("chest_" + s + "_thigh", chest, thorax, thigh, t.centre, t.a);
  }
  auto belt = [&](std::string name, Vector2d anchor, const std::string& segment,
                  Eigen::Vector3d point, const ForceLaw& law) {
    Belt b;
    b.name = std::move(name);
    b.anchor = anchor;
    for (std::size_t i = 0; i < segments.size(); ++i)
      if (segments[i].name == segment) b.segment = static_cast<int>(i);
    b.point = point;
    b.law = law;
    b.damping = config.belt_damping;
    // On a stroking seat the anchors ride the bucket (EnergyAbsorberConfig): anchored to the
    // sled, the straps would hold the occupant up against the stroke (V2's torso strap pulled
    // 2600 lb down on the shoulders as the bucket left them behind).
    b.body = pan_body;
    env.belts.push_back(b);
  };
  if (config.restraint != Restraint::kNone) {
    // Over the iliac crests, placed so that the strap's line of action (down and aft to the
    // anchor) passes close to the pelvis mass centre: a point 4 in ahead of the centre made the
    // strap's downward pull a lever that rolled the pelvis 127 deg forward under the belt, a
    // point low on the pelvis rolls it out of the belt (submarining).
    belt("lap_belt", config.lap_anchor, "lower_torso",
         segments[0].ellipses[0].centre + Eigen::Vector3d(1.0, 0, -4.0) * kInch, config.lap_law);
  }
  if (config.restraint == Restraint::kLapShoulder) {
    belt("shoulder_belt", config.shoulder_anchor, "upper_torso",
         Eigen::Vector3d(4.2, 0, -2.5) * kInch, config.shoulder_law);
  }
  return env;
}

bool IsStructureAhead(const std::string& surface) {
  return surface == "seat_ahead" || surface == "bulkhead";
}

std::vector<std::pair<std::string, double>> OverlapsAhead(const SimulationConfig& config) {
  std::vector<std::pair<std::string, double>> out;
  if (config.front == FrontKind::kNone) return out;
  const VectorQ q = PostureCoordinates(config.posture, config.occupant);
  ModelOptions o;
  o.sled.pitch = config.sled.pitch;
  const OccupantModel model(config.occupant, BuildEnvironment(config, config.occupant), o);
  Evaluation e;
  model.Evaluate(0, q, VectorQ::Zero(), &e);
  const Environment& env = model.environment();
  for (std::size_t i = 0; i < env.contacts.size(); ++i) {
    const PlaneContact& pc = env.contacts[i];
    if (IsStructureAhead(env.surfaces[pc.surface].name) && e.contact_force[i] > 0) {
      const SegmentData& seg = config.occupant[pc.segment];
      out.emplace_back(seg.name + " " + seg.ellipses[pc.ellipse].name, e.contact_deflection[i]);
    }
  }
  return out;
}

VectorQ PostureCoordinates(const Posture& posture, const std::vector<SegmentData>& segments) {
  VectorQ q = VectorQ::Zero();
  q[0] = posture.root.x();
  q[1] = posture.root.y();
  auto pitch = [&](const std::string& name) {
    const auto it = posture.pitch.find(name);
    CRASHREEL_ASSERT(it != posture.pitch.end());
    return it->second;
  };
  q[2] = pitch(segments[0].name);
  for (std::size_t i = 1; i < segments.size(); ++i)
    q[OccupantModel::Coordinate(static_cast<int>(i))] =
        pitch(segments[i].name) - pitch(segments[i].parent);
  return q;
}

HicResult SimpleHic(const std::vector<double>& t, const std::vector<double>& a, double window) {
  HicResult best;
  const std::size_t n = t.size();
  if (n < 2) return best;
  std::vector<double> prefix(n, 0.0);
  for (std::size_t i = 1; i < n; ++i)
    prefix[i] = prefix[i - 1] + 0.5 * (a[i] + a[i - 1]) * (t[i] - t[i - 1]);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    for (std::size_t j = i + 1; j < n && t[j] - t[i] <= window + 1e-12; ++j) {
      const double d = t[j] - t[i];
      const double mean = (prefix[j] - prefix[i]) / d;
      if (mean <= 0) continue;
      const double hic = d * std::pow(mean, 2.5);
      if (hic > best.value) best = {hic, t[i], t[j]};
    }
  }
  return best;
}

namespace {

using Y = Eigen::Matrix<double, 2 * kDofs + 2, 1>;

Y Derivative(const OccupantModel& model, double t, const Y& y, Evaluation* e) {
  const VectorQ q = y.head<kDofs>(), qd = y.segment<kDofs>(kDofs);
  model.Evaluate(t, q, qd, e);
  Y d;
  d.head<kDofs>() = qd;
  d.segment<kDofs>(kDofs) = e->qdd;
  d[2 * kDofs] = e->power_dissipative;
  d[2 * kDofs + 1] = e->power_external;
  return d;
}

void Rk4(const OccupantModel& model, double h, IntegratorState* s, Evaluation* first) {
  Y y;
  y << s->q, s->qd, s->work_dissipative, s->work_external;
  Evaluation scratch;
  const Y k1 = Derivative(model, s->t, y, first ? first : &scratch);
  const Y k2 = Derivative(model, s->t + h / 2, y + h / 2 * k1, &scratch);
  const Y k3 = Derivative(model, s->t + h / 2, y + h / 2 * k2, &scratch);
  const Y k4 = Derivative(model, s->t + h, y + h * k3, &scratch);
  y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  s->q = y.head<kDofs>();
  s->qd = y.segment<kDofs>(kDofs);
  s->work_dissipative = y[2 * kDofs];
  s->work_external = y[2 * kDofs + 1];
  s->t += h;
}

ModelOptions Options(const SimulationConfig& c) {
  ModelOptions o;
  o.frame = c.frame;
  o.sled = c.sled;
  o.gravity = c.gravity;
  return o;
}

}  // namespace

void StepRk4(const OccupantModel& model, double h, IntegratorState* s) {
  Rk4(model, h, s, nullptr);
}

PreparedRun Prepare(const SimulationConfig& config) {
  std::vector<SegmentData> segments = config.occupant;
  const VectorQ q0 = PostureCoordinates(config.posture, segments);
  Environment env = BuildEnvironment(config, segments);
  // Settle at 1 g on the still sled, in the sled frame.
  ModelOptions still = Options(config);
  still.frame = ModelOptions::Frame::kSledFrame;
  still.sled = SledMotion{};
  still.sled.pitch = config.sled.pitch;
  // Settling is relaxation to a static state: mass-proportional damping (modes decay at 20/s,
  // e^-6 over 300 ms) that the run itself does not have, so the run starts at rest.
  still.relaxation = 40;
  still.lock_structure = true;  // the seat is rigid until the pulse: z = 0 at t = 0
  OccupantModel settle(segments, env, still);
  settle.SetNeutral(q0);
  settle.FitBelts(q0, config.belt_slack);
  const int settle_steps = static_cast<int>(std::llround(config.settle / config.step));
  IntegratorState s;
  auto run_settle = [&](const VectorQ& start) {
    s = IntegratorState{};
    s.q = start;
    for (int i = 0; i < settle_steps; ++i) StepRk4(settle, config.step, &s);
  };
  // Settling to rest in the posture asked for. The joints' tone alone lets the head droop and
  // the arms swing (the deck's springs are centred on the posture, so gravity moves it), so
  // the free joints get the constant torque that holds them at 1 g, as an ATD's joints are set
  // to just hold a limb: from the generalised forces at rest in the target posture (M q̈ = Q,
  // so Q = 0 on a joint's coordinate means it stays). The target is the requested posture on
  // the support the occupant settled onto: the lower torso where it came to rest on the
  // cushions, the upper torso at its requested pitch (the lumbar joint takes up the pelvis's
  // roll), neck, head and arms at their requested angles, hips and knees where the pan and
  // the floor put the legs. Two passes: the holds move the root a little.
  std::vector<int> held, legs;
  for (const char* name : {"upper_torso", "neck", "head", "right_upper_arm", "right_forearm",
                           "left_upper_arm", "left_forearm"})
    if (const int i = settle.SegmentIndex(name); i >= 0)
      held.push_back(OccupantModel::Coordinate(i));
  for (const char* name : {"right_thigh", "right_lower_leg", "left_thigh", "left_lower_leg"})
    if (const int i = settle.SegmentIndex(name); i >= 0)
      legs.push_back(OccupantModel::Coordinate(i));
  const int lumbar = OccupantModel::Coordinate(settle.SegmentIndex("upper_torso"));
  VectorQ target = q0, hold = VectorQ::Zero();
  if (settle_steps > 0) {
    for (int pass = 0; pass < 2; ++pass) {
      run_settle(target);
      target = s.q;
      for (int c : held) target[c] = q0[c];
      target[lumbar] = q0[2] + q0[lumbar] - s.q[2];
      settle.SetNeutral(target);
      Evaluation e;
      settle.Evaluate(0, target, VectorQ::Zero(), &e);
      for (int c : held) hold[c] -= e.generalised_force[c];
      for (int c : legs) hold[c] -= e.generalised_force[c];
      settle.SetHold(hold);
    }
  }
  run_settle(target);

  PreparedRun run{OccupantModel(segments, settle.environment(), Options(config)), s.q, s.qd};
  run.model.SetNeutral(target);
  run.model.SetHold(hold);
  if (config.frame == ModelOptions::Frame::kGroundFrame) {
    const Eigen::Matrix2d r = PitchMatrix(config.sled.pitch);
    const Vector2d p = r * s.q.head<2>(), v = r * s.qd.head<2>();
    run.q.head<2>() = p;
    run.q[2] += config.sled.pitch;
    run.qd.head<2>() = v + Vector2d(config.sled.initial_speed, 0);
  }
  return run;
}

const Channel* RunResult::Find(const std::string& name) const {
  for (const Channel& c : channels)
    if (c.name == name) return &c;
  return nullptr;
}

Run ToRun(const RunResult& result, const std::string& title) {
  Run run;
  run.title = title;
  run.source = "crashreel simulate";
  const std::size_t n = result.segment_names.size();
  run.poses.order = result.segment_names;
  for (std::size_t i = 0; i < n; ++i) {
    SegmentTrack& track = run.poses.segments[result.segment_names[i]];
    track.times = result.pose_times;
    for (std::size_t k = 0; k < result.pose_times.size(); ++k) {
      const Vector2d& p = result.pose_position[k][i];  // (x, z) in the sled frame
      track.poses.push_back({Eigen::Vector3d(p.x(), result.lateral[i], p.y()),
                             Eigen::Quaterniond(Eigen::AngleAxisd(result.pose_pitch[k][i],
                                                                  Eigen::Vector3d::UnitY()))});
    }
  }
  for (std::size_t b = 0; b < result.structure_names.size(); ++b) {
    const std::string& name = result.structure_names[b];
    run.poses.order.push_back(name);
    SegmentTrack& track = run.poses.segments[name];
    track.times = result.pose_times;
    for (const auto& sample : result.structure_pose) {
      const Vector2d p = sample[b].Translation();
      track.poses.push_back(
          {Eigen::Vector3d(p.x(), 0, p.y()),
           Eigen::Quaterniond(Eigen::AngleAxisd(sample[b].pitch, Eigen::Vector3d::UnitY()))});
    }
  }
  if (!result.pose_times.empty()) {
    SegmentTrack sled;
    sled.times = result.pose_times;
    const Eigen::Quaterniond pitch(Eigen::AngleAxisd(result.sled_pitch, Eigen::Vector3d::UnitY()));
    for (double x : result.sled_position) sled.poses.push_back({Eigen::Vector3d(x, 0, 0), pitch});
    run.sled = std::move(sled);
  }
  run.channels = result.channels;
  for (const auto& [name, c] : {std::pair{"head_strike", &result.head_strike},
                                std::pair{"head_knee_contact", &result.head_knee}})
    if (c->happened)
      run.events.push_back({name, c->time, c->end, c->with, c->speed, Quantity::kVelocity});
  return run;
}

RunResult Simulate(const SimulationConfig& config, const std::function<void(double)>& progress) {
  CRASHREEL_ASSERT(config.step > 0 && config.duration > 0 && config.output_interval > 0);
  PreparedRun run = Prepare(config);
  const OccupantModel& model = run.model;
  const auto& segments = model.segments();
  const Environment& env = model.environment();
  const bool sled_frame = config.frame == ModelOptions::Frame::kSledFrame;
  RunResult r;
  r.occupant = config.occupant_name;
  for (const auto& s : segments) r.segment_names.push_back(s.name);
  for (const StructureBody& b : env.bodies) r.structure_names.push_back(b.name);
  r.lateral = model.lateral();
  r.sled_pitch = config.sled.pitch;

  const int head = model.SegmentIndex("head"), chest = model.SegmentIndex("upper_torso");
  const int pelvis = model.SegmentIndex("lower_torso");
  // The signals, each a channel and how to read it from the evaluation at a sample; `frame`
  // is the ground frame's acceleration in the formulation frame's axes (zero in the ground
  // frame formulation, the sled's in the sled frame one), so accelerations are absolute.
  struct Signal {
    Channel channel;
    std::function<double(const Evaluation&, const Vector2d& frame)> read;
  };
  std::vector<Signal> signals;
  auto add = [&](std::string name, Quantity quantity, std::string description, auto read) {
    Channel c;
    c.name = std::move(name);
    c.quantity = quantity;
    c.description = std::move(description);
    c.unit_of_origin = std::string(SiUnit(quantity));
    c.source = "crashreel simulate";
    signals.push_back({std::move(c), read});
  };
  for (const auto& [body, index, what] :
       {std::tuple{"head", head, "head CG"}, std::tuple{"chest", chest, "upper torso CG"},
        std::tuple{"pelvis", pelvis, "lower torso CG"}}) {
    const int b = index;
    auto accel = [b](const Evaluation& e, const Vector2d& frame) {
      return Vector2d(PitchMatrix(e.angle[b]).transpose() * (e.acceleration[b] + frame));
    };
    add(std::string(body) + "_ax", Quantity::kAcceleration, std::string(what) + " x acceleration",
        [accel](const Evaluation& e, const Vector2d& f) { return accel(e, f).x(); });
    add(std::string(body) + "_az", Quantity::kAcceleration, std::string(what) + " z acceleration",
        [accel](const Evaluation& e, const Vector2d& f) { return accel(e, f).y(); });
    add(std::string(body) + "_ar", Quantity::kAcceleration,
        std::string(what) + " resultant acceleration",
        [accel](const Evaluation& e, const Vector2d& f) { return accel(e, f).norm(); });
  }
  // The lumbar load cell (SAE J211: loads of the pelvis on everything above, tension and
  // flexion positive): at the column's bottom in its axes (OccupantModel::LumbarLoadCell).
  const std::string lumbar = model.HasColumn() ? "lumbar load cell" : "lumbar pin reaction";
  add("lumbar_fx", Quantity::kForce, lumbar + " shear (x forward)",
      [&model](const Evaluation& e, const Vector2d&) { return model.LumbarLoadCell(e).fx; });
  add("lumbar_fz", Quantity::kForce, lumbar + " axial force (tension +)",
      [&model](const Evaluation& e, const Vector2d&) { return model.LumbarLoadCell(e).fz; });
  add("lumbar_my", Quantity::kMoment, lumbar + " moment (flexion +)",
      [&model](const Evaluation& e, const Vector2d&) { return model.LumbarLoadCell(e).my; });
  add("lumbar_compression", Quantity::kForce, "lumbar compression (-Fz, 0 in tension)",
      [&model](const Evaluation& e, const Vector2d&) {
        return std::max(0.0, -model.LumbarLoadCell(e).fz);
      });
  if (model.HasColumn())
    add("lumbar_deformation", Quantity::kLength, "lumbar column axial deformation (elongation +)",
        [](const Evaluation& e, const Vector2d&) { return e.spine.deformation; });
  // The upper neck (SAE J211: loads of the neck on the head at the occipital condyle, the head
  // pivot; head axes, tension and flexion positive): Newton on the head, and the pivot's torque.
  {
    auto neck = [&model, head](const Evaluation& e) {
      const Vector2d f =
          model.segments()[head].mass * e.acceleration[head] - e.external_force[head];
      return Vector2d(PitchMatrix(e.angle[head]).transpose() * f);
    };
    add("neck_upper_fx", Quantity::kForce, "upper neck shear on the head (head x)",
        [neck](const Evaluation& e, const Vector2d&) { return neck(e).x(); });
    add("neck_upper_fz", Quantity::kForce, "upper neck axial force on the head (tension +)",
        [neck](const Evaluation& e, const Vector2d&) { return neck(e).y(); });
    add("neck_upper_my", Quantity::kMoment, "upper neck moment at the condyle (flexion +)",
        [head](const Evaluation& e, const Vector2d&) { return e.joint_torque[head]; });
  }
  // Femur axial loads at the Part 572 load cell, 4.25 in from the knee's centre of rotation
  // (572.11(d)): what acts on the femur beyond the cell (the knee's reaction from the lower leg
  // and the thigh's contact forces applied beyond it), along the femur (hip to knee), tension
  // positive. The inertia of the femur's last 4.25 in is left out (the thigh is one body).
  for (const char* side : {"right", "left"}) {
    const int thigh = model.SegmentIndex(std::string(side) + "_thigh");
    const int leg = model.SegmentIndex(std::string(side) + "_lower_leg");
    const SegmentData& t = segments[thigh];
    const Vector2d hip(t.joint_in_child.x(), t.joint_in_child.z());
    const Vector2d knee(segments[leg].joint_in_parent.x(), segments[leg].joint_in_parent.z());
    const Vector2d axis = (knee - hip).normalized();  // thigh frame
    const Vector2d cell = knee - 4.25 * kInch * axis;
    std::vector<std::size_t> on_thigh, spheres;
    for (std::size_t i = 0; i < env.contacts.size(); ++i)
      if (env.contacts[i].segment == thigh) on_thigh.push_back(i);
    for (std::size_t i = 0; i < env.sphere_contacts.size(); ++i)
      if (env.sphere_contacts[i].segment_b == thigh) spheres.push_back(i);
    const double leg_mass = segments[leg].mass;
    add(std::string("femur_") + side + "_fz", Quantity::kForce,
        std::string(side) + " femur axial force at the load cell (tension +)",
        [&env, thigh, leg, axis, cell, on_thigh, spheres, leg_mass](const Evaluation& e,
                                                                    const Vector2d&) {
          const Eigen::Matrix2d rot = PitchMatrix(e.angle[thigh]);
          const Vector2d e_axis = rot * axis, cell_now = e.position[thigh] + rot * cell;
          // The leg's reaction on the thigh: −(m a − F) of the leg.
          Vector2d f = e.external_force[leg] - leg_mass * e.acceleration[leg];
          for (std::size_t i : on_thigh)
            if ((e.contact_point[i] - cell_now).dot(e_axis) > 0) f += e.contact_vector[i];
          for (std::size_t i : spheres) {
            const SphereContact& sc = env.sphere_contacts[i];
            const Vector2d at =
                e.position[thigh] + rot * Vector2d(sc.centre_b.x(), sc.centre_b.z());
            if ((at - cell_now).dot(e_axis) > 0) f -= e.sphere_vector[i];
          }
          return f.dot(e_axis);
        });
  }
  // The seat structure: each body's coordinate and its law's resistance; the seat pan's
  // acceleration along its z axis (absolute: the sled's and its own).
  for (std::size_t b = 0; b < env.bodies.size(); ++b) {
    const StructureBody& sb = env.bodies[b];
    const bool slider = sb.joint == StructureBody::Joint::kSlider;
    const std::string name = slider ? "seat_stroke" : sb.name + "_rotation";
    add(name, slider ? Quantity::kLength : Quantity::kAngle,
        slider ? "seat stroke along its direction" : sb.name + " rotation (forward fold +)",
        [b](const Evaluation& e, const Vector2d&) { return e.structure_coordinate[b]; });
    add(slider ? "seat_absorber_force" : sb.name + "_torque",
        slider ? Quantity::kForce : Quantity::kMoment,
        slider ? "energy absorber force" : sb.name + " law torque (resisting +)",
        [b](const Evaluation& e, const Vector2d&) { return -e.structure_force[b]; });
  }
  {
    int pan = -1;
    for (std::size_t b = 0; b < env.bodies.size(); ++b)
      if (env.bodies[b].name == "seat_pan") pan = static_cast<int>(b);
    const double sled_pitch = config.sled.pitch;
    const SledMotion sled = config.sled;
    add("seat_az", Quantity::kAcceleration, "seat pan z acceleration (its axes)",
        [pan, sled_pitch, sled](const Evaluation& e, const Vector2d&) {
          // The sled's acceleration in its own axes, plus the pan's relative to it.
          Vector2d a = PitchMatrix(sled_pitch).transpose() * Vector2d(sled.Acceleration(e.time), 0);
          double pitch = 0;
          if (pan >= 0) {
            a += e.structure_accel[pan];
            pitch = e.structure[pan].pitch;
          }
          return Vector2d(PitchMatrix(pitch).transpose() * a).y();
        });
  }
  // The shoulder belt is the upper-torso strap of FAR 25.562(c)(6).
  for (std::size_t i = 0; i < env.belts.size(); ++i)
    add(env.belts[i].name == "shoulder_belt" ? "torso_strap" : env.belts[i].name, Quantity::kForce,
        env.belts[i].name + " tension",
        [i](const Evaluation& e, const Vector2d&) { return e.belt_force[i]; });
  struct Where {
    std::size_t first;  // the signal of its _px (then _pz, _fx, _fz, _dent_lo, _dent_hi)
    std::size_t contact;
  };
  std::vector<Where> where;
  for (std::size_t i = 0; i < env.contacts.size(); ++i) {
    const PlaneContact& c = env.contacts[i];
    const std::string base = env.surfaces[c.surface].name + "_" + segments[c.segment].name + "_" +
                             segments[c.segment].ellipses[c.ellipse].name;
    add(base + "_force", Quantity::kForce, "normal force",
        [i](const Evaluation& e, const Vector2d&) { return e.contact_force[i]; });
    add(base + "_deflection", Quantity::kLength, "penetration depth",
        [i](const Evaluation& e, const Vector2d&) { return e.contact_deflection[i]; });
    // Where the law applied the normal force and its components (sled frame): the arrows of
    // `forces:`. Kept only for contacts that touched (below).
    where.push_back({signals.size(), i});
    add(base + "_px", Quantity::kLength, "point of action x (sled frame; 0 while apart)",
        [i](const Evaluation& e, const Vector2d&) { return e.contact_sled_point[i].x(); });
    add(base + "_pz", Quantity::kLength, "point of action z (sled frame; 0 while apart)",
        [i](const Evaluation& e, const Vector2d&) { return e.contact_sled_point[i].y(); });
    add(base + "_fx", Quantity::kForce, "normal force on the segment, sled x",
        [i](const Evaluation& e, const Vector2d&) {
          return e.contact_force[i] * e.contact_normal[i].x();
        });
    add(base + "_fz", Quantity::kForce, "normal force on the segment, sled z",
        [i](const Evaluation& e, const Vector2d&) {
          return e.contact_force[i] * e.contact_normal[i].y();
        });
    // The dent's ends along the face from the point, (−_fz, _fx) positive: the ellipse's chord
    // at the undeformed face, within the face.
    add(base + "_dent_lo", Quantity::kLength, "the dent's lower end along the face from the point",
        [i](const Evaluation& e, const Vector2d&) { return e.contact_dent_lo[i]; });
    add(base + "_dent_hi", Quantity::kLength, "the dent's upper end along the face from the point",
        [i](const Evaluation& e, const Vector2d&) { return e.contact_dent_hi[i]; });
  }
  for (std::size_t i = 0; i < env.sphere_contacts.size(); ++i) {
    add(env.sphere_contacts[i].name + "_force", Quantity::kForce, "normal force",
        [i](const Evaluation& e, const Vector2d&) { return e.sphere_force[i]; });
    add(env.sphere_contacts[i].name + "_deflection", Quantity::kLength, "penetration depth",
        [i](const Evaluation& e, const Vector2d&) { return e.sphere_deflection[i]; });
  }
  std::vector<double> channel_times;

  const long steps = std::lround(config.duration / config.step);
  const long pose_every = std::max(1L, std::lround(config.output_interval / config.step));
  const long channel_every = std::max(1L, std::lround(1e-4 / config.step));
  IntegratorState s;
  s.q = run.q;
  s.qd = run.qd;
  if (!(s.q.allFinite() && s.qd.allFinite())) {
    r.diverged_at = 0;  // settling already failed
    return r;
  }
  const double energy0 = model.KineticEnergy(s.q, s.qd) + model.PotentialEnergy(s.q);
  double max_residual = 0;
  Vector2d head0 = Vector2d::Zero();
  Evaluation e;
  for (long k = 0; k <= steps; ++k) {
    const bool last = k == steps;
    // The first RK4 stage evaluates exactly at (t, q, q̇): the channels come from it.
    IntegratorState next = s;
    if (!last) {
      Rk4(model, config.step, &next, &e);
    } else {
      model.Evaluate(s.t, s.q, s.qd, &e);
    }
    if (k % pose_every == 0 || last) {
      std::vector<Vector2d> pos;
      std::vector<double> pitch;
      model.SledFramePlacement(s.t, s.q, &pos, &pitch);
      if (k == 0) head0 = pos[head];
      r.head_excursion = std::max(r.head_excursion, pos[head].x() - head0.x());
      if (k % pose_every == 0) {
        r.pose_times.push_back(s.t);
        r.pose_position.push_back(pos);
        r.pose_pitch.push_back(pitch);
        r.sled_position.push_back(config.sled.Position(s.t));
        r.structure_pose.push_back(model.StructurePlacement(s.q, s.qd));
      }
      if (sled_frame) {
        const double ke = model.KineticEnergy(s.q, s.qd);
        r.peak_kinetic_energy = std::max(r.peak_kinetic_energy, ke);
        const double residual =
            ke + model.PotentialEnergy(s.q) - s.work_dissipative - s.work_external - energy0;
        max_residual = std::max(max_residual, std::abs(residual));
      }
    }
    if (k % channel_every == 0) {
      channel_times.push_back(s.t);
      // Accelerations of the ground frame, in segment axes.
      const Vector2d frame_accel = sled_frame
                                       ? Vector2d(PitchMatrix(config.sled.pitch).transpose() *
                                                  Vector2d(config.sled.Acceleration(s.t), 0))
                                       : Vector2d::Zero();
      for (Signal& sig : signals) sig.channel.values.push_back(sig.read(e, frame_accel));
    }
    // Head strike: the head's contacts with the structure ahead, and with the knees.
    auto record = [&](HeadContact* c, bool touching, const std::string& with) {
      if (!touching) return;
      if (!c->happened) {
        c->happened = true;
        c->with = with;
        c->time = s.t;
        Vector2d v = e.velocity[head];
        if (!sled_frame) v -= Vector2d(config.sled.Velocity(s.t), 0);
        c->speed = v.norm();
      }
      c->end = s.t;
    };
    for (std::size_t i = 0; i < env.contacts.size(); ++i) {
      const PlaneContact& pc = env.contacts[i];
      const std::string& sname = env.surfaces[pc.surface].name;
      record(&r.head_strike,
             pc.segment == head && e.contact_force[i] > 0 && IsStructureAhead(sname), sname);
    }
    for (std::size_t i = 0; i < env.sphere_contacts.size(); ++i)
      record(&r.head_knee, e.sphere_force[i] > 0 && env.sphere_contacts[i].segment_a == head,
             env.sphere_contacts[i].name);
    if (progress && k % 200 == 0) progress(static_cast<double>(k) / static_cast<double>(steps));
    if (!last && !(next.q.allFinite() && next.qd.allFinite())) {
      r.diverged_at = s.t;  // a step too coarse for the stiffest element: nothing after is data
      break;
    }
    if (!last) s = next;
  }
  r.energy_error = r.peak_kinetic_energy > 0 ? max_residual / r.peak_kinetic_energy : 0;
  r.channel_time = TimeBase::Of(std::move(channel_times));
  // A contact that never touched has no point of action: its five channels are left out.
  std::vector<bool> keep(signals.size(), true);
  for (const Where& w : where) {
    bool touched = false;
    for (double f : signals[w.first + 2].channel.values) touched = touched || f != 0;
    for (double f : signals[w.first + 3].channel.values) touched = touched || f != 0;
    if (!touched)
      for (std::size_t k = 0; k < 6; ++k) keep[w.first + k] = false;  // _px .. _dent_hi
  }
  for (std::size_t k = 0; k < signals.size(); ++k) {
    if (!keep[k]) continue;
    Signal& sig = signals[k];
    sig.channel.time = r.channel_time;
    sig.channel.values.resize(r.channel_time->times.size());  // a diverged run stops mid-sample
    r.channels.push_back(std::move(sig.channel));
  }
  return r;
}

}  // namespace crashreel::dynamics
