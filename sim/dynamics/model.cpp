#include "sim/dynamics/model.hpp"

#include <Eigen/Cholesky>
#include <array>
#include <cmath>
#include <limits>

#include "sim/kinematics/error.hpp"

namespace crashreel::dynamics {

using Eigen::Matrix2d;
using Eigen::Vector2d;

Matrix2d PitchMatrix(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Matrix2d r;
  r << c, s, -s, c;
  return r;
}

namespace {

using Jacobian = Eigen::Matrix<double, 2, kDofs>;

Vector2d Xz(const Eigen::Vector3d& v) { return {v.x(), v.z()}; }
// d/dθ of R(θ) v, written with r = R(θ) v: (r_z, −r_x).
Vector2d Perp(const Vector2d& r) { return {r.y(), -r.x()}; }

// 0 when loading (rate >= 0), rising smoothly to 1 as the unloading rate passes `speed`.
double UnloadingBlend(double rate, double speed) {
  if (rate >= 0) return 0;
  const double s = std::min(1.0, -rate / speed);
  return s * s * (3 - 2 * s);
}

}  // namespace

double ForceLaw::Force(double d) const {
  if (d <= 0) return 0;
  if (kind == Kind::kExponential) return A * std::expm1(B * d);
  return d * (k1 + d * (k2 + d * k3));
}

double ForceLaw::Energy(double d) const {
  if (d <= 0) return 0;
  if (kind == Kind::kExponential) return A * (std::expm1(B * d) / B - d);
  return d * d * (k1 / 2 + d * (k2 / 3 + d * k3 / 4));
}

namespace {

// Force of a compliant element at deflection d and deflection rate dd; `elastic` gets the
// conservative part. Never pulls.
double ElementForce(const ForceLaw& law, const Damping& damping, bool dissipation,
                    double unloading_speed, double d, double dd, double* elastic) {
  const double f = law.Force(d);
  *elastic = f;
  if (!dissipation) return f;
  double force = f * (1 - damping.hysteresis * UnloadingBlend(dd, unloading_speed));
  const double c = law.kind == ForceLaw::Kind::kExponential ? damping.viscous * std::exp(law.B * d)
                                                            : damping.viscous;
  force += c * dd;
  return std::max(0.0, force);
}

}  // namespace

SolidTouch SolidContact(const Surface& sf, const Eigen::Vector2d& centre,
                        const Eigen::Matrix2d& r_el, double a, double c) {
  // The ellipse's reach along a unit direction (its support distance from the centre) and the
  // boundary point there.
  auto reach = [&](const Vector2d& dir) {
    const Vector2d l = r_el.transpose() * dir;
    return std::sqrt(a * a * l.x() * l.x() + c * c * l.y() * l.y());
  };
  auto support = [&](const Vector2d& dir) {
    const Vector2d l = r_el.transpose() * dir;
    return Vector2d(centre + r_el * (Vector2d(a * a * l.x(), c * c * l.y()) / reach(dir)));
  };
  // The depth is min over pushes u (u·n >= 0) of f(u) = h_solid(u) + reach(−u) − centre·u:
  // the distance from the centre to the boundary of the solid grown by the ellipse. Its
  // candidates: u = n (the face), u = ±t (a finite end's face) and, between n and an end's
  // face, the corner's arc. Any candidate <= 0 separates them.
  const Vector2d& n = sf.normal;
  const Vector2d& t = sf.tangent;
  SolidTouch best{(sf.origin - centre).dot(n) + reach(-n), Vector2d::Zero(), n};
  if (best.depth <= 0) return best;
  best.point = support(-n);
  struct End {
    Vector2d corner, nu;
  };
  std::array<End, 2> ends;
  int count = 0;
  for (const double end : {sf.s_max, sf.s_min}) {
    if (std::abs(end) >= 1e8) continue;  // unbounded that way
    const End e{sf.origin + end * t, end == sf.s_max ? t : Vector2d(-t)};
    const double f = (e.corner - centre).dot(e.nu) + reach(-e.nu);
    if (f <= 0) return {f, Vector2d::Zero(), e.nu};
    if (f < best.depth) best = {f, support(-e.nu), e.nu};
    ends[count++] = e;
  }
  for (int k = 0; k < count; ++k) {
    const End& e = ends[k];
    // Pushes along the arc from n (w = 0) to the end's face (w = 1), without trigonometry.
    auto push = [&](double w) { return Vector2d(((1 - w) * n + w * e.nu).normalized()); };
    auto f = [&](double w) {
      const Vector2d u = push(w);
      return (e.corner - centre).dot(u) + reach(-u);
    };
    // The arc's least f: f can have two local minima on it (the ellipse's reach has two, one
    // per minor-axis direction), so neither the corner's closest point on the ellipse nor a
    // local search from one end will do: 12 samples, then golden section on the best bracket.
    constexpr int kSamples = 12;
    int at = 0;
    double lowest = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= kSamples; ++i) {
      const double v = f(static_cast<double>(i) / kSamples);
      if (v < lowest) lowest = v, at = i;
    }
    double lo = static_cast<double>(std::max(0, at - 1)) / kSamples;
    double hi = static_cast<double>(std::min(kSamples, at + 1)) / kSamples;
    constexpr double kGolden = 0.6180339887498949;
    double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
    double f1 = f(x1), f2 = f(x2);
    for (int i = 0; i < 24; ++i) {  // the bracket shrinks to 2e-6
      if (f1 < f2) {
        hi = x2, x2 = x1, f2 = f1, x1 = hi - kGolden * (hi - lo), f1 = f(x1);
      } else {
        lo = x1, x1 = x2, f1 = f2, x2 = lo + kGolden * (hi - lo), f2 = f(x2);
      }
    }
    const double w = 0.5 * (lo + hi), v = f(w);
    if (v <= 0) return {v, Vector2d::Zero(), push(w)};  // apart round the corner
    if (v < best.depth) best = {v, support(-push(w)), push(w)};
  }
  return best;
}

struct OccupantModel::Kin {
  std::vector<double> theta, omega;
  std::vector<Vector2d> pos, vel, bias;
  std::array<Vector2d, kDofs> origin;  // the point each rotational coordinate turns about

  // ∂p/∂q of a point p (formulation frame) fixed to segment i.
  Jacobian PointJacobian(const std::vector<int>& path, const Vector2d& p) const {
    Jacobian j = Jacobian::Zero();
    j(0, 0) = 1;
    j(1, 1) = 1;
    for (int k : path) j.col(k) = Perp(p - origin[k]);
    return j;
  }
};

OccupantModel::OccupantModel(std::vector<SegmentData> segments, Environment environment,
                             ModelOptions options)
    : segments_(std::move(segments)),
      environment_(std::move(environment)),
      options_(std::move(options)) {
  CRASHREEL_ASSERT(segments_.size() == kDofs - 2);
  const int n = static_cast<int>(segments_.size());
  parent_.assign(n, -1);
  path_.assign(n, {});
  jp_.assign(n, Vector2d::Zero());
  jc_.assign(n, Vector2d::Zero());
  lateral_.assign(n, 0.0);
  above_lumbar_.assign(n, false);
  for (int i = 0; i < n; ++i) {
    const SegmentData& s = segments_[i];
    if (i == 0) {
      CRASHREEL_ASSERT(s.parent.empty());
      path_[0] = {2};
      continue;
    }
    parent_[i] = SegmentIndex(s.parent);
    CRASHREEL_ASSERT(parent_[i] >= 0 && parent_[i] < i);
    path_[i] = path_[parent_[i]];
    path_[i].push_back(Coordinate(i));
    jp_[i] = Xz(s.joint_in_parent);
    jc_[i] = Xz(s.joint_in_child);
    lateral_[i] = lateral_[parent_[i]] + s.joint_in_parent.y() - s.joint_in_child.y();
    above_lumbar_[i] = s.name == "upper_torso" || above_lumbar_[parent_[i]];
  }
  stop_time_ = options_.sled.StopTime();
}

int OccupantModel::SegmentIndex(const std::string& name) const {
  for (std::size_t i = 0; i < segments_.size(); ++i)
    if (segments_[i].name == name) return static_cast<int>(i);
  return -1;
}

double OccupantModel::TotalMass() const {
  double m = 0;
  for (const auto& s : segments_) m += s.mass;
  return m;
}

void OccupantModel::SetNeutral(const VectorQ& q) { neutral_ = q; }

void OccupantModel::SetHold(const VectorQ& tau) {
  hold_ = tau;
  hold_.head<3>().setZero();
}

OccupantModel::Frame2 OccupantModel::SledFrame(double t) const {
  Frame2 f;
  const SledMotion& sled = options_.sled;
  const double a = t >= stop_time_ ? 0.0 : -sled.pulse.Deceleration(t);
  const Matrix2d r = PitchMatrix(sled.pitch);  // sled -> ground
  const Vector2d g(0, options_.gravity);
  if (options_.frame == ModelOptions::Frame::kSledFrame) {
    f.gravity = r.transpose() * g;
    f.pseudo = -(r.transpose() * Vector2d(a, 0));
  } else {
    const double tt = std::min(t, stop_time_);
    f.r = r;
    f.p = Vector2d(sled.initial_speed * tt - sled.pulse.DistanceLost(tt), 0);
    f.v = Vector2d(t >= stop_time_ ? 0.0 : sled.initial_speed - sled.pulse.SpeedLost(t), 0);
    f.gravity = g;
  }
  return f;
}

void OccupantModel::Kinematics(const VectorQ& q, const VectorQ& qd, Kin* k) const {
  const int n = static_cast<int>(segments_.size());
  k->theta.resize(n);
  k->omega.resize(n);
  k->pos.resize(n);
  k->vel.resize(n);
  k->bias.resize(n);
  k->theta[0] = q[2];
  k->omega[0] = qd[2];
  k->pos[0] = Vector2d(q[0], q[1]);
  k->vel[0] = Vector2d(qd[0], qd[1]);
  k->bias[0] = Vector2d::Zero();
  k->origin[2] = k->pos[0];
  for (int i = 1; i < n; ++i) {
    const int p = parent_[i], c = Coordinate(i);
    k->theta[i] = k->theta[p] + q[c];
    k->omega[i] = k->omega[p] + qd[c];
    const Vector2d a = PitchMatrix(k->theta[p]) * jp_[i];  // parent centre -> joint
    const Vector2d b = PitchMatrix(k->theta[i]) * jc_[i];  // segment centre -> joint
    const Vector2d joint = k->pos[p] + a;
    k->origin[c] = joint;
    k->pos[i] = joint - b;
    k->vel[i] = k->vel[p] + k->omega[p] * Perp(a) - k->omega[i] * Perp(b);
    // R'' v = −R v for a planar rotation: the centripetal terms of the chain.
    k->bias[i] = k->bias[p] - k->omega[p] * k->omega[p] * a + k->omega[i] * k->omega[i] * b;
  }
}

double OccupantModel::JointTorque(int i, double angle, double rate, double* conservative) const {
  const JointResistance& j = segments_[i].joint;
  const double x = angle - neutral_[Coordinate(i)];
  double spring = -j.linear * x;
  const double excess = std::abs(x) - j.stop;
  double stop = 0;
  if (excess > 0) stop = -(x > 0 ? 1 : -1) * j.quadratic * excess * excess;
  double limit = 0;
  if (angle > j.limit_high)
    limit = -j.limit_quadratic * (angle - j.limit_high) * (angle - j.limit_high);
  if (angle < j.limit_low)
    limit = j.limit_quadratic * (j.limit_low - angle) * (j.limit_low - angle);
  const double hold = hold_[Coordinate(i)];
  *conservative = hold + spring + stop + limit;
  if (!options_.dissipation) return *conservative;
  // Unloading: the excess shrinks (rate towards neutral). The stop's dissipation blends in
  // over 0.5 rad/s of unloading rate (joints swing at 10-50 rad/s in a run): a 0.05 rad/s
  // switch cost RK4 its order, and halving the step moved a head-knee impact's HIC by 1.7 %.
  const double opening = x > 0 ? rate : -rate;
  stop *= 1 - j.dissipation * UnloadingBlend(opening, 0.5);
  // Beyond a limit, unloading is a rate back into the range (the limit torque's sign).
  const double limit_opening = limit < 0 ? rate : -rate;
  limit *= 1 - j.dissipation * UnloadingBlend(limit_opening, 0.5);
  return hold + spring + stop + limit - j.viscous * rate;
}

void OccupantModel::Evaluate(double t, const VectorQ& q, const VectorQ& qd, Evaluation* out) const {
  Kin k;
  Kinematics(q, qd, &k);
  const int n = static_cast<int>(segments_.size());
  const Frame2 sled = SledFrame(t);
  out->position = k.pos;
  out->velocity = k.vel;
  out->angle = k.theta;
  out->rate = k.omega;
  out->external_force.assign(n, Vector2d::Zero());
  out->power_dissipative = 0;
  out->power_external = 0;

  Eigen::Matrix<double, kDofs, kDofs> m = Eigen::Matrix<double, kDofs, kDofs>::Zero();
  VectorQ rhs = VectorQ::Zero();
  std::vector<Jacobian> jac(n);
  for (int i = 0; i < n; ++i) {
    const SegmentData& s = segments_[i];
    jac[i] = k.PointJacobian(path_[i], k.pos[i]);
    m.noalias() += s.mass * jac[i].transpose() * jac[i];
    for (int a : path_[i])
      for (int b : path_[i]) m(a, b) += s.inertia(1, 1);
    const Vector2d f = s.mass * (sled.gravity + sled.pseudo);
    out->external_force[i] += f;
    rhs.noalias() += jac[i].transpose() * (f - s.mass * k.bias[i]);
    out->power_external += s.mass * sled.pseudo.dot(k.vel[i]);
  }
  // Joint torques act on their relative coordinates directly.
  for (int i = 1; i < n; ++i) {
    const int c = Coordinate(i);
    double elastic = 0;
    const double tau = JointTorque(i, q[c], qd[c], &elastic);
    rhs[c] += tau;
    out->power_dissipative += (tau - elastic) * qd[c];
  }

  const Environment& env = environment_;
  out->contact_force.assign(env.contacts.size(), 0.0);
  out->contact_deflection.assign(env.contacts.size(), 0.0);
  out->contact_friction.assign(env.contacts.size(), 0.0);
  out->contact_rate.assign(env.contacts.size(), 0.0);
  out->sphere_force.assign(env.sphere_contacts.size(), 0.0);
  out->sphere_deflection.assign(env.sphere_contacts.size(), 0.0);
  out->belt_force.assign(env.belts.size(), 0.0);
  out->belt_elongation.assign(env.belts.size(), 0.0);
  if (options_.contacts) {
    for (std::size_t c = 0; c < env.contacts.size(); ++c) {
      const PlaneContact& pc = env.contacts[c];
      const Surface& sf = env.surfaces[pc.surface];
      const ContactEllipse& el = segments_[pc.segment].ellipses[pc.ellipse];
      const int i = pc.segment;
      // The ellipse in the sled frame.
      const Matrix2d r_seg = sled.r.transpose() * PitchMatrix(k.theta[i]);
      const Vector2d centre = sled.r.transpose() * (k.pos[i] - sled.p) + r_seg * Xz(el.centre);
      const Matrix2d r_el = r_seg * PitchMatrix(el.pitch);
      const SolidTouch touch = SolidContact(sf, centre, r_el, el.a, el.c);
      if (!(touch.depth > 0)) continue;
      const Vector2d p_f = sled.p + sled.r * touch.point;  // formulation frame
      const Jacobian jp = k.PointJacobian(path_[i], p_f);
      const Vector2d v_rel = sled.r.transpose() * (jp * qd - sled.v);
      const Vector2d slide(-touch.push.y(), touch.push.x());
      const double rate = -v_rel.dot(touch.push), slip = v_rel.dot(slide);
      double elastic = 0;
      const double fn = ElementForce(sf.law, sf.damping, options_.dissipation,
                                     options_.unloading_speed, touch.depth, rate, &elastic);
      double ft = 0;
      if (options_.dissipation && sf.friction > 0)
        ft = -sf.friction * fn * slip /
             std::sqrt(slip * slip + options_.slip_speed * options_.slip_speed);
      const Vector2d force = sled.r * (fn * touch.push + ft * slide);
      rhs.noalias() += jp.transpose() * force;
      out->external_force[i] += force;
      out->power_dissipative += -(fn - elastic) * rate + ft * slip;
      out->contact_force[c] = fn;
      out->contact_deflection[c] = touch.depth;
      out->contact_friction[c] = ft;
      out->contact_rate[c] = rate;
    }
    for (std::size_t c = 0; c < env.sphere_contacts.size(); ++c) {
      const SphereContact& sc = env.sphere_contacts[c];
      const int a = sc.segment_a, b = sc.segment_b;
      const Vector2d pa = k.pos[a] + PitchMatrix(k.theta[a]) * Xz(sc.centre_a);
      const Vector2d pb = k.pos[b] + PitchMatrix(k.theta[b]) * Xz(sc.centre_b);
      const Vector2d gap = pa - pb;
      const double dist = gap.norm();
      const double depth = sc.radius_a + sc.radius_b - dist;
      if (depth <= 0 || dist <= 0) continue;
      const Vector2d u = gap / dist;  // b -> a
      const Jacobian ja = k.PointJacobian(path_[a], pa), jb = k.PointJacobian(path_[b], pb);
      const double rate = -u.dot(ja * qd - jb * qd);
      double elastic = 0;
      const double fn = ElementForce(sc.law, sc.damping, options_.dissipation,
                                     options_.unloading_speed, depth, rate, &elastic);
      rhs.noalias() += ja.transpose() * (fn * u) - jb.transpose() * (fn * u);
      out->external_force[a] += fn * u;
      out->external_force[b] -= fn * u;
      out->power_dissipative += -(fn - elastic) * rate;
      out->sphere_force[c] = fn;
      out->sphere_deflection[c] = depth;
    }
    for (std::size_t c = 0; c < env.belts.size(); ++c) {
      const Belt& belt = env.belts[c];
      const int i = belt.segment;
      const Vector2d p = k.pos[i] + PitchMatrix(k.theta[i]) * Xz(belt.point);
      const Vector2d anchor = sled.p + sled.r * belt.anchor;
      const Vector2d span = p - anchor;
      const double length = span.norm();
      const double stretch = length - belt.rest_length;
      if (stretch <= 0 || length <= 0) continue;
      const Vector2d u = span / length;
      const Jacobian jp = k.PointJacobian(path_[i], p);
      const double rate = u.dot(jp * qd - sled.v);
      double elastic = 0;
      const double tension = ElementForce(belt.law, belt.damping, options_.dissipation,
                                          options_.unloading_speed, stretch, rate, &elastic);
      rhs.noalias() -= jp.transpose() * (tension * u);
      out->external_force[i] -= tension * u;
      out->power_dissipative += -(tension - elastic) * rate;
      out->belt_force[c] = tension;
      out->belt_elongation[c] = stretch;
    }
  }

  if (options_.relaxation > 0) {
    const VectorQ drag = -options_.relaxation * (m * qd);
    rhs += drag;
    out->power_dissipative += drag.dot(qd);
  }
  out->generalised_force = rhs;
  out->qdd = m.ldlt().solve(rhs);
  out->acceleration.resize(n);
  for (int i = 0; i < n; ++i) out->acceleration[i] = jac[i] * out->qdd + k.bias[i];
}

Eigen::Vector2d OccupantModel::LumbarForce(const Evaluation& e) const {
  // Newton on everything above the lumbar joint: Σ (m a − F_ext) is what the joint supplies.
  Vector2d f = Vector2d::Zero();
  for (std::size_t i = 0; i < segments_.size(); ++i)
    if (above_lumbar_[i]) f += segments_[i].mass * e.acceleration[i] - e.external_force[i];
  return f;
}

double OccupantModel::KineticEnergy(const VectorQ& q, const VectorQ& qd) const {
  Kin k;
  Kinematics(q, qd, &k);
  double e = 0;
  for (std::size_t i = 0; i < segments_.size(); ++i)
    e += 0.5 * segments_[i].mass * k.vel[i].squaredNorm() +
         0.5 * segments_[i].inertia(1, 1) * k.omega[i] * k.omega[i];
  return e;
}

double OccupantModel::PotentialEnergy(const VectorQ& q) const {
  Kin k;
  Kinematics(q, VectorQ::Zero(), &k);
  const Frame2 sled = SledFrame(0);
  double e = 0;
  for (std::size_t i = 0; i < segments_.size(); ++i)
    e -= segments_[i].mass * sled.gravity.dot(k.pos[i]);
  for (std::size_t i = 1; i < segments_.size(); ++i) {
    const JointResistance& j = segments_[i].joint;
    const int c = Coordinate(static_cast<int>(i));
    const double x = q[c] - neutral_[c];
    e += 0.5 * j.linear * x * x - hold_[c] * q[c];
    const double excess = std::abs(x) - j.stop;
    if (excess > 0) e += j.quadratic * excess * excess * excess / 3;
    const double angle = q[c];
    const double beyond = std::max(angle - j.limit_high, j.limit_low - angle);
    if (beyond > 0) e += j.limit_quadratic * beyond * beyond * beyond / 3;
  }
  if (!options_.contacts) return e;
  const Environment& env = environment_;
  for (const PlaneContact& pc : env.contacts) {
    const Surface& sf = env.surfaces[pc.surface];
    const ContactEllipse& el = segments_[pc.segment].ellipses[pc.ellipse];
    const int i = pc.segment;
    const Matrix2d r_seg = PitchMatrix(k.theta[i]);
    const Vector2d centre = k.pos[i] + r_seg * Xz(el.centre);
    const Matrix2d r_el = r_seg * PitchMatrix(el.pitch);
    const double depth = SolidContact(sf, centre, r_el, el.a, el.c).depth;
    if (depth > 0) e += sf.law.Energy(depth);
  }
  for (const SphereContact& sc : env.sphere_contacts) {
    const Vector2d pa = k.pos[sc.segment_a] + PitchMatrix(k.theta[sc.segment_a]) * Xz(sc.centre_a);
    const Vector2d pb = k.pos[sc.segment_b] + PitchMatrix(k.theta[sc.segment_b]) * Xz(sc.centre_b);
    e += sc.law.Energy(sc.radius_a + sc.radius_b - (pa - pb).norm());
  }
  for (const Belt& belt : env.belts) {
    const Vector2d p = k.pos[belt.segment] + PitchMatrix(k.theta[belt.segment]) * Xz(belt.point);
    e += belt.law.Energy((p - belt.anchor).norm() - belt.rest_length);
  }
  return e;
}

Eigen::Vector2d OccupantModel::LinearMomentum(const VectorQ& q, const VectorQ& qd) const {
  Kin k;
  Kinematics(q, qd, &k);
  Vector2d p = Vector2d::Zero();
  for (std::size_t i = 0; i < segments_.size(); ++i) p += segments_[i].mass * k.vel[i];
  return p;
}

double OccupantModel::AngularMomentum(const VectorQ& q, const VectorQ& qd) const {
  Kin k;
  Kinematics(q, qd, &k);
  double h = 0;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    // About +y: (r × m v)_y = m (r_z v_x − r_x v_z).
    const Vector2d& r = k.pos[i];
    const Vector2d& v = k.vel[i];
    h += segments_[i].mass * (r.y() * v.x() - r.x() * v.y()) +
         segments_[i].inertia(1, 1) * k.omega[i];
  }
  return h;
}

void OccupantModel::FitBelts(const VectorQ& q, double slack) {
  Kin k;
  Kinematics(q, VectorQ::Zero(), &k);
  for (Belt& belt : environment_.belts) {
    const Vector2d p = k.pos[belt.segment] + PitchMatrix(k.theta[belt.segment]) * Xz(belt.point);
    belt.rest_length = (p - belt.anchor).norm() + slack;
  }
}

void OccupantModel::SledFramePlacement(double t, const VectorQ& q,
                                       std::vector<Eigen::Vector2d>* position,
                                       std::vector<double>* angle) const {
  Kin k;
  Kinematics(q, VectorQ::Zero(), &k);
  const Frame2 sled = SledFrame(t);
  const double pitch =
      options_.frame == ModelOptions::Frame::kGroundFrame ? options_.sled.pitch : 0;
  position->resize(segments_.size());
  angle->resize(segments_.size());
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    (*position)[i] = sled.r.transpose() * (k.pos[i] - sled.p);
    (*angle)[i] = k.theta[i] - pitch;
  }
}

}  // namespace crashreel::dynamics
