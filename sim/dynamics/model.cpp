#include "sim/dynamics/model.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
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

namespace {

// The table's segment that holds d > 0: its start (x0, f0) and slope; the last segment goes on
// beyond the last point.
struct TableSegment {
  double x0 = 0, f0 = 0, slope = 0;
  std::size_t index = 0;  // of its end point
};
TableSegment SegmentAt(const std::vector<double>& x, const std::vector<double>& f, double d) {
  const std::size_t n = x.size();
  std::size_t i = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), d) - x.begin());
  if (i >= n) i = n - 1;
  TableSegment s;
  s.index = i;
  s.x0 = i == 0 ? 0 : x[i - 1];
  s.f0 = i == 0 ? 0 : f[i - 1];
  s.slope = (f[i] - s.f0) / (x[i] - s.x0);
  return s;
}

}  // namespace

double ForceLaw::Force(double d) const {
  if (d <= 0) return 0;
  if (kind == Kind::kExponential) return A * std::expm1(B * d);
  if (kind == Kind::kTable) {
    if (table_x.empty()) return 0;
    const TableSegment s = SegmentAt(table_x, table_f, d);
    return s.f0 + s.slope * (d - s.x0);
  }
  return d * (k1 + d * (k2 + d * k3));
}

double ForceLaw::Energy(double d) const {
  if (d <= 0) return 0;
  if (kind == Kind::kExponential) return A * (std::expm1(B * d) / B - d);
  if (kind == Kind::kTable) {
    if (table_x.empty()) return 0;
    const TableSegment s = SegmentAt(table_x, table_f, d);
    // The trapezoids of the whole segments before d's, then d's own part.
    double e = 0, x0 = 0, f0 = 0;
    for (std::size_t i = 0; i < s.index; ++i) {
      e += 0.5 * (f0 + table_f[i]) * (table_x[i] - x0);
      x0 = table_x[i];
      f0 = table_f[i];
    }
    const double u = d - s.x0;
    return e + u * (s.f0 + 0.5 * s.slope * u);
  }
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

namespace {

// A surface's face where it is now (a structure body's surface moves with it).
struct Face {
  Vector2d origin, tangent, normal;
  double s_min, s_max;
};

SolidTouch FaceContact(const Face& sf, const Eigen::Vector2d& centre, const Eigen::Matrix2d& r_el,
                       double a, double c);

}  // namespace

SolidTouch SolidContact(const Surface& sf, const Eigen::Vector2d& centre,
                        const Eigen::Matrix2d& r_el, double a, double c) {
  return FaceContact({sf.origin, sf.tangent, sf.normal, sf.s_min, sf.s_max}, centre, r_el, a, c);
}

namespace {

SolidTouch FaceContact(const Face& sf, const Eigen::Vector2d& centre, const Eigen::Matrix2d& r_el,
                       double a, double c) {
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

bool Translational(int k) { return k == kLumbarShear || k == kLumbarAxial; }

constexpr double kStopUnloadingRate = 5.0;  // rad/s

}  // namespace

double StructureLaw::Level(double x) const {
  if (level_x.empty()) return 0;
  if (x <= level_x.front()) return level.front();
  if (x >= level_x.back()) return level.back();
  std::size_t i = 1;
  while (level_x[i] < x) ++i;
  const double s = (x - level_x[i - 1]) / (level_x[i] - level_x[i - 1]);
  return level[i - 1] + s * (level[i] - level[i - 1]);
}

Eigen::Vector2d StructurePose::Point(const Eigen::Vector2d& rest) const {
  return origin + PitchMatrix(pitch) * (rest - reference);
}

std::vector<StructurePose> OccupantModel::StructurePlacement(const VectorQ& q,
                                                             const VectorQ& qd) const {
  const auto& bodies = environment_.bodies;
  std::vector<StructurePose> pose(bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const StructureBody& body = bodies[b];
    const StructurePose parent = body.parent < 0 ? StructurePose{} : pose[body.parent];
    const double z = q[kStructureBase + b], zd = qd[kStructureBase + b];
    const Matrix2d rp = PitchMatrix(parent.pitch);
    StructurePose& p = pose[b];
    p.pitch = parent.pitch;
    p.rate = parent.rate;
    if (body.joint == StructureBody::Joint::kSlider) {
      // The parent's reference point, moved along the axis (turned with the parent).
      p.reference = parent.reference;
      const Vector2d a = rp * body.axis * z, slide = rp * body.axis * zd;
      p.origin = parent.origin + a;
      p.velocity = parent.velocity + parent.rate * Perp(a) + slide;
      p.bias = parent.bias - parent.rate * parent.rate * a + 2 * parent.rate * Perp(slide);
    } else {
      p.reference = body.pivot;
      const Vector2d a = rp * (body.pivot - parent.reference);
      p.origin = parent.origin + a;
      p.velocity = parent.velocity + parent.rate * Perp(a);
      p.bias = parent.bias - parent.rate * parent.rate * a;
      p.pitch += body.sense * z;
      p.rate += body.sense * zd;
    }
  }
  return pose;
}

namespace {

// ∂p/∂q of a point p (sled frame, now) of structure body b: its coordinate chain.
Jacobian StructureJacobian(const std::vector<StructureBody>& bodies,
                           const std::vector<StructurePose>& pose, int b, const Vector2d& p) {
  Jacobian j = Jacobian::Zero();
  for (int k = b; k >= 0; k = bodies[k].parent) {
    const StructureBody& body = bodies[k];
    const int c = kStructureBase + k;
    if (body.joint == StructureBody::Joint::kSlider) {
      const double parent_pitch = body.parent < 0 ? 0.0 : pose[body.parent].pitch;
      j.col(c) = PitchMatrix(parent_pitch) * body.axis;
    } else {
      j.col(c) = body.sense * Perp(p - pose[k].origin);
    }
  }
  return j;
}

// The law's generalised force on a structure coordinate; `elastic` gets its conservative part.
double StructureForce(const StructureLaw& law, bool dissipation, double z, double zd,
                      double* elastic) {
  double f = -law.stiffness * z;
  if (z > law.high) f -= law.stop_stiffness * (z - law.high);
  if (z < law.low) f += law.stop_stiffness * (law.low - z);
  *elastic = f;
  if (!dissipation) return f;
  f -= law.viscous * zd;
  const double level = law.Level(z);
  if (level > 0) f -= level * zd / std::sqrt(zd * zd + law.rate * law.rate);
  return f;
}

Face FaceNow(const Surface& sf, const std::vector<StructurePose>& pose) {
  if (sf.body < 0) return {sf.origin, sf.tangent, sf.normal, sf.s_min, sf.s_max};
  const StructurePose& p = pose[sf.body];
  const Matrix2d r = PitchMatrix(p.pitch);
  return {p.Point(sf.origin), r * sf.tangent, r * sf.normal, sf.s_min, sf.s_max};
}

double StructureEnergy(const StructureLaw& law, double z) {
  double e = 0.5 * law.stiffness * z * z;
  if (z > law.high) e += 0.5 * law.stop_stiffness * (z - law.high) * (z - law.high);
  if (z < law.low) e += 0.5 * law.stop_stiffness * (law.low - z) * (law.low - z);
  return e;
}

}  // namespace

struct OccupantModel::Kin {
  std::vector<double> theta, omega;
  std::vector<Vector2d> pos, vel, bias;
  std::array<Vector2d, kDofs> origin;  // the point each rotational coordinate turns about
  std::array<Vector2d, kDofs> axis;    // the direction each translational coordinate moves

  // ∂p/∂q of a point p (formulation frame) fixed to segment i.
  Jacobian PointJacobian(const std::vector<int>& path, const Vector2d& p) const {
    Jacobian j = Jacobian::Zero();
    j(0, 0) = 1;
    j(1, 1) = 1;
    for (int k : path) j.col(k) = Translational(k) ? axis[k] : Perp(p - origin[k]);
    return j;
  }
};

OccupantModel::OccupantModel(std::vector<SegmentData> segments, Environment environment,
                             ModelOptions options)
    : segments_(std::move(segments)),
      environment_(std::move(environment)),
      options_(std::move(options)) {
  CRASHREEL_ASSERT(segments_.size() == 12);
  const int n = static_cast<int>(segments_.size());
  parent_.assign(n, -1);
  path_.assign(n, {});
  jp_.assign(n, Vector2d::Zero());
  jc_.assign(n, Vector2d::Zero());
  lateral_.assign(n, 0.0);
  above_lumbar_.assign(n, false);
  rot_path_.assign(n, {});
  for (int i = 0; i < n; ++i) {
    const SegmentData& s = segments_[i];
    CRASHREEL_ASSERT(s.column.empty() || s.name == "upper_torso");
    if (i == 0) {
      CRASHREEL_ASSERT(s.parent.empty());
      path_[0] = {2};
      rot_path_[0] = {2};
      continue;
    }
    parent_[i] = SegmentIndex(s.parent);
    CRASHREEL_ASSERT(parent_[i] >= 0 && parent_[i] < i);
    path_[i] = path_[parent_[i]];
    path_[i].push_back(Coordinate(i));
    rot_path_[i] = rot_path_[parent_[i]];
    rot_path_[i].push_back(Coordinate(i));
    if (!s.column.empty()) {
      CRASHREEL_ASSERT(parent_[i] == 0);
      lumbar_ = i;
      column_ = s.column;
      if (column_.free_in_shear) path_[i].push_back(kLumbarShear);
      path_[i].push_back(kLumbarAxial);
    }
    jp_[i] = Xz(s.joint_in_parent);
    jc_[i] = Xz(s.joint_in_child);
    lateral_[i] = lateral_[parent_[i]] + s.joint_in_parent.y() - s.joint_in_child.y();
    above_lumbar_[i] = s.name == "upper_torso" || above_lumbar_[parent_[i]];
  }
  stop_time_ = options_.sled.StopTime();
  for (const SphereContact& sc : environment_.sphere_contacts) {
    const double y = std::abs(lateral_[sc.segment_a] + sc.centre_a.y() - lateral_[sc.segment_b] -
                              sc.centre_b.y());
    const double sum = sc.radius_a + sc.radius_b, wide = sc.width_a + sc.radius_b;
    if (sc.width_a <= 0) {
      sphere_reach_.push_back(sum);
    } else {
      sphere_reach_.push_back(y < wide ? sum * std::sqrt(1 - (y / wide) * (y / wide)) : 0.0);
    }
  }
  CRASHREEL_ASSERT(environment_.bodies.size() <= kStructureDofs);
  moved_.assign(n, {});
  for (int i = 0; i < n; ++i) {
    moved_[i] = {0, 1};
    moved_[i].insert(moved_[i].end(), path_[i].begin(), path_[i].end());
  }
  for (std::size_t b = 0; b < environment_.bodies.size(); ++b)
    CRASHREEL_ASSERT(environment_.bodies[b].parent < static_cast<int>(b));
  PlaceColumn();
}

void OccupantModel::PlaceColumn() {
  if (column_.empty()) return;
  // Unstressed in the neutral posture: its top tangent along the thorax's up axis there, its
  // top node at the thorax's joint point.
  const double beta = neutral_[Coordinate(lumbar_)] - column_.RestTopAngle();
  column_axes_ = PitchMatrix(beta) * Eigen::Vector2d(1, -1).asDiagonal();
  column_base_ = jp_[lumbar_] - column_axes_ * column_.RestTop();
}

SpineLoads OccupantModel::Column(const VectorQ& q) const {
  CRASHREEL_ASSERT(!column_.empty());
  const int c = Coordinate(lumbar_);
  const Eigen::Vector3d d(q[kLumbarShear], q[kLumbarAxial], q[c] - neutral_[c]);
  const Vector2d top = column_.RestTop() + d.head<2>();
  // Newton starts from the last solution (the top moves little between evaluations).
  SpineLoads loads = SolveSpine(column_, top, column_.RestTopAngle() + d[2], &column_state_);
  return loads;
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

void OccupantModel::SetNeutral(const VectorQ& q) {
  neutral_ = q;
  PlaceColumn();
}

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
  // The structure moves relative to the sled in either formulation.
  f.structure_pseudo = -(r.transpose() * Vector2d(a, 0));
  f.structure_load = r.transpose() * g + f.structure_pseudo;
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
    const Matrix2d rp = PitchMatrix(k->theta[p]);
    Vector2d offset = jp_[i], slide = Vector2d::Zero();  // the joint in the parent, its rate
    if (i == lumbar_) {
      // The column's top node, displaced along the column's base axes (fixed in the pelvis).
      offset += column_axes_ * Vector2d(q[kLumbarShear], q[kLumbarAxial]);
      slide = rp * column_axes_ * Vector2d(qd[kLumbarShear], qd[kLumbarAxial]);
      k->axis[kLumbarShear] = rp * column_axes_.col(0);
      k->axis[kLumbarAxial] = rp * column_axes_.col(1);
    }
    const Vector2d a = rp * offset;                        // parent centre -> joint
    const Vector2d b = PitchMatrix(k->theta[i]) * jc_[i];  // segment centre -> joint
    const Vector2d joint = k->pos[p] + a;
    k->origin[c] = joint;
    k->pos[i] = joint - b;
    k->vel[i] = k->vel[p] + k->omega[p] * Perp(a) + slide - k->omega[i] * Perp(b);
    // R'' v = −R v for a planar rotation: the centripetal terms of the chain, and the Coriolis
    // term of the sliding joint in the turning parent.
    k->bias[i] = k->bias[p] - k->omega[p] * k->omega[p] * a + 2 * k->omega[p] * Perp(slide) +
                 k->omega[i] * k->omega[i] * b;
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
  if (angle > j.limit_high) {
    const double b = angle - j.limit_high;
    limit = -b * b * (j.limit_quadratic + j.limit_cubic * b);
  }
  if (angle < j.limit_low) {
    const double b = j.limit_low - angle;
    limit = b * b * (j.limit_quadratic + j.limit_cubic * b);
  }
  const double hold = hold_[Coordinate(i)];
  *conservative = hold + spring + stop + limit;
  if (!options_.dissipation) return *conservative;
  // Unloading: the excess shrinks (rate towards neutral). The stop's dissipation blends in
  // over kStopUnloadingRate of unloading rate (joints swing at 10-50 rad/s in a run): a
  // 0.05 rad/s switch cost RK4 its order (halving the step moved a head-knee impact's HIC by
  // 1.7 %), and 0.5 rad/s still switched within a step where a loaded stop turns at
  // 8000 rad/s² (the head's on the seat ahead: halving the step moved its peak by 26 %).
  const double opening = x > 0 ? rate : -rate;
  stop *= 1 - j.dissipation * UnloadingBlend(opening, kStopUnloadingRate);
  // Beyond a limit, unloading is a rate back into the range (the limit torque's sign).
  const double limit_opening = limit < 0 ? rate : -rate;
  limit *= 1 - j.dissipation * UnloadingBlend(limit_opening, kStopUnloadingRate);
  const double w0 = options_.joint_friction_rate;
  const double friction =
      j.friction > 0 ? -j.friction * rate / std::sqrt(rate * rate + w0 * w0) : 0.0;
  return hold + spring + stop + limit - j.viscous * rate + friction;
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
    // Only the root's translations and the segment's path move it: M's entries there.
    const std::vector<int>& path = moved_[i];
    for (std::size_t a = 0; a < path.size(); ++a)
      for (std::size_t b = a; b < path.size(); ++b) {
        const double v = s.mass * jac[i].col(path[a]).dot(jac[i].col(path[b]));
        m(path[a], path[b]) += v;
        if (b != a) m(path[b], path[a]) += v;
      }
    for (int a : rot_path_[i])
      for (int b : rot_path_[i]) m(a, b) += s.inertia(1, 1);
    const Vector2d f = s.mass * (sled.gravity + sled.pseudo);
    out->external_force[i] += f;
    const Vector2d load = f - s.mass * k.bias[i];
    for (int a : path) rhs[a] += jac[i].col(a).dot(load);
    out->power_external += s.mass * sled.pseudo.dot(k.vel[i]);
  }
  // Joint torques act on their relative coordinates directly.
  out->joint_torque.assign(n, 0.0);
  for (int i = 1; i < n; ++i) {
    const int c = Coordinate(i);
    double elastic = 0;
    const double tau = JointTorque(i, q[c], qd[c], &elastic);
    rhs[c] += tau;
    out->joint_torque[i] = tau;
    out->power_dissipative += (tau - elastic) * qd[c];
  }
  // The lumbar column: the end loads that hold its top node where the thorax puts it are,
  // reversed, its generalised forces on the top's coordinates (Castigliano: they are the
  // gradient of its strain energy).
  if (!column_.empty()) {
    out->spine = Column(q);
    rhs[kLumbarShear] -= out->spine.top_force.x();
    rhs[kLumbarAxial] -= out->spine.top_force.y();
    rhs[Coordinate(lumbar_)] -= out->spine.top_moment;
    if (!column_.free_in_shear) {
      rhs[kLumbarShear] = 0;
      m(kLumbarShear, kLumbarShear) = 1;  // locked (it is in no segment's path)
    }
  } else {
    out->spine = SpineLoads{};
    m(kLumbarShear, kLumbarShear) = m(kLumbarAxial, kLumbarAxial) = 1;  // locked
  }

  // The seat structure: its bodies' inertia, gravity and the pulse's pseudo-force in the sled
  // frame (its coordinates are relative to the sled in either formulation), and their laws.
  const Environment& env = environment_;
  out->time = t;
  out->structure = StructurePlacement(q, qd);
  out->structure_force.assign(env.bodies.size(), 0.0);
  out->structure_coordinate.assign(env.bodies.size(), 0.0);
  for (std::size_t b = 0; b < env.bodies.size(); ++b)
    out->structure_coordinate[b] = q[kStructureBase + b];
  for (std::size_t b = 0; b < env.bodies.size(); ++b) {
    const StructureBody& body = env.bodies[b];
    const StructurePose& pose = out->structure[b];
    const Vector2d cg = pose.Point(body.centre);
    const Jacobian j = StructureJacobian(env.bodies, out->structure, static_cast<int>(b), cg);
    const auto js = j.rightCols<kStructureDofs>();  // only the structure's coordinates move it
    m.bottomRightCorner<kStructureDofs, kStructureDofs>().noalias() +=
        body.mass * js.transpose() * js;
    double w_c[kStructureDofs] = {0, 0, 0, 0};  // the body's rotation per coordinate
    for (int c = static_cast<int>(b); c >= 0; c = env.bodies[c].parent)
      if (env.bodies[c].joint == StructureBody::Joint::kHinge) w_c[c] = env.bodies[c].sense;
    for (int a = 0; a < kStructureDofs; ++a)
      for (int c = 0; c < kStructureDofs; ++c)
        m(kStructureBase + a, kStructureBase + c) += body.inertia * w_c[a] * w_c[c];
    const Vector2d w = cg - pose.origin;
    const Vector2d v_cg = pose.velocity + pose.rate * Perp(w);
    const Vector2d bias_cg = pose.bias - pose.rate * pose.rate * w;
    rhs.tail<kStructureDofs>().noalias() +=
        js.transpose() * (body.mass * (sled.structure_load - bias_cg));
    out->power_external += body.mass * sled.structure_pseudo.dot(v_cg);
    const int c = kStructureBase + static_cast<int>(b);
    double elastic = 0;
    const double f = StructureForce(body.law, options_.dissipation, q[c], qd[c], &elastic);
    rhs[c] += f;
    out->structure_force[b] = f;
    out->power_dissipative += (f - elastic) * qd[c];
  }
  out->contact_force.assign(env.contacts.size(), 0.0);
  out->contact_deflection.assign(env.contacts.size(), 0.0);
  out->contact_friction.assign(env.contacts.size(), 0.0);
  out->contact_rate.assign(env.contacts.size(), 0.0);
  out->sphere_force.assign(env.sphere_contacts.size(), 0.0);
  out->sphere_deflection.assign(env.sphere_contacts.size(), 0.0);
  out->sphere_vector.assign(env.sphere_contacts.size(), Vector2d::Zero());
  out->contact_point.assign(env.contacts.size(), Vector2d::Zero());
  out->contact_vector.assign(env.contacts.size(), Vector2d::Zero());
  out->contact_sled_point.assign(env.contacts.size(), Vector2d::Zero());
  out->contact_normal.assign(env.contacts.size(), Vector2d::Zero());
  out->contact_dent_lo.assign(env.contacts.size(), 0.0);
  out->contact_dent_hi.assign(env.contacts.size(), 0.0);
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
      const Face face = FaceNow(sf, out->structure);
      const SolidTouch touch = FaceContact(face, centre, r_el, el.a, el.c);
      if (!(touch.depth > 0)) continue;
      const Vector2d p_f = sled.p + sled.r * touch.point;  // formulation frame
      const Jacobian jp = k.PointJacobian(path_[i], p_f);
      Vector2d v_rel = sled.r.transpose() * (jp * qd - sled.v);
      Jacobian js = Jacobian::Zero();
      if (sf.body >= 0) {
        js = StructureJacobian(env.bodies, out->structure, sf.body, touch.point);
        v_rel -= js * qd;
      }
      const Vector2d slide(-touch.push.y(), touch.push.x());
      const double rate = -v_rel.dot(touch.push), slip = v_rel.dot(slide);
      double elastic = 0;
      const double fn = ElementForce(sf.law, sf.damping, options_.dissipation,
                                     options_.unloading_speed, touch.depth, rate, &elastic);
      double ft = 0;
      if (options_.dissipation && sf.friction > 0) {
        // Viscous below the slip speed, and never steeper than the viscosity limit (a heavily
        // loaded contact coming to a stop: its regularisation widens with the load).
        const double v =
            std::max(options_.slip_speed, sf.friction * fn / options_.friction_viscosity);
        ft = -sf.friction * fn * slip / std::sqrt(slip * slip + v * v);
      }
      const Vector2d force = sled.r * (fn * touch.push + ft * slide);
      rhs.noalias() += jp.transpose() * force;
      if (sf.body >= 0) rhs.noalias() -= js.transpose() * (fn * touch.push + ft * slide);
      out->external_force[i] += force;
      out->power_dissipative += -(fn - elastic) * rate + ft * slip;
      out->contact_force[c] = fn;
      out->contact_deflection[c] = touch.depth;
      out->contact_point[c] = p_f;
      out->contact_vector[c] = force;
      out->contact_sled_point[c] = touch.point;
      out->contact_normal[c] = touch.push;
      {
        // The line through point + depth push, along the surface (square to the push), in the
        // ellipse's axes: (u + s v) with (x/a)^2 + (z/c)^2 = 1, a quadratic in s.
        const Vector2d u = r_el.transpose() * (touch.point + touch.depth * touch.push - centre);
        const Vector2d v = r_el.transpose() * Vector2d(-touch.push.y(), touch.push.x());
        const double qa = v.x() * v.x() / (el.a * el.a) + v.y() * v.y() / (el.c * el.c);
        const double qb = 2 * (u.x() * v.x() / (el.a * el.a) + u.y() * v.y() / (el.c * el.c));
        const double qc = u.x() * u.x() / (el.a * el.a) + u.y() * u.y() / (el.c * el.c) - 1;
        const double disc = qb * qb - 4 * qa * qc;
        if (disc > 0 && qa > 0) {
          double lo = (-qb - std::sqrt(disc)) / (2 * qa), hi = (-qb + std::sqrt(disc)) / (2 * qa);
          // Within the face: its parameter along the tangent is linear in s (the face's line
          // itself for a contact on the face, its projection for one at an end's corner).
          const Vector2d slide_dir(-touch.push.y(), touch.push.x());
          const double along = slide_dir.dot(face.tangent);
          if (std::abs(along) > 0.1) {
            const double base =
                (touch.point + touch.depth * touch.push - face.origin).dot(face.tangent);
            double a = (face.s_min - base) / along, b = (face.s_max - base) / along;
            if (a > b) std::swap(a, b);
            lo = std::max(lo, a);
            hi = std::min(hi, b);
          }
          out->contact_dent_lo[c] = std::min(lo, 0.0);
          out->contact_dent_hi[c] = std::max(hi, 0.0);
        }
      }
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
      const double depth = sphere_reach_[c] - dist;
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
      out->sphere_vector[c] = fn * u;
    }
    for (std::size_t c = 0; c < env.belts.size(); ++c) {
      const Belt& belt = env.belts[c];
      const int i = belt.segment;
      const Vector2d p = k.pos[i] + PitchMatrix(k.theta[i]) * Xz(belt.point);
      Vector2d anchor_s = belt.anchor, anchor_v = Vector2d::Zero();  // sled frame
      Jacobian js = Jacobian::Zero();
      if (belt.body >= 0) {
        anchor_s = out->structure[belt.body].Point(belt.anchor);
        js = StructureJacobian(env.bodies, out->structure, belt.body, anchor_s);
        anchor_v = js * qd;
      }
      const Vector2d anchor = sled.p + sled.r * anchor_s;
      const Vector2d span = p - anchor;
      const double length = span.norm();
      const double stretch = length - belt.rest_length;
      if (stretch <= 0 || length <= 0) continue;
      const Vector2d u = span / length;
      const Jacobian jp = k.PointJacobian(path_[i], p);
      const double rate = u.dot(jp * qd - sled.v - sled.r * anchor_v);
      double elastic = 0;
      const double tension = ElementForce(belt.law, belt.damping, options_.dissipation,
                                          options_.unloading_speed, stretch, rate, &elastic);
      rhs.noalias() -= jp.transpose() * (tension * u);
      if (belt.body >= 0) rhs.noalias() += js.transpose() * (sled.r.transpose() * (tension * u));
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
  // Structure coordinates without a body, or all of them while settling, stay where they are.
  for (int b = 0; b < kStructureDofs; ++b) {
    if (b < static_cast<int>(env.bodies.size()) && !options_.lock_structure) continue;
    const int c = kStructureBase + b;
    m.row(c).setZero();
    m.col(c).setZero();
    m(c, c) = 1;
    rhs[c] = 0;
  }
  out->generalised_force = rhs;
  // The occupant and the structure are coupled by forces only: M is block diagonal.
  out->qdd.head<kOccupantDofs>() =
      m.topLeftCorner<kOccupantDofs, kOccupantDofs>().ldlt().solve(rhs.head<kOccupantDofs>());
  if (env.bodies.empty() || options_.lock_structure) {
    out->qdd.tail<kStructureDofs>().setZero();
  } else {
    out->qdd.tail<kStructureDofs>() =
        m.bottomRightCorner<kStructureDofs, kStructureDofs>().ldlt().solve(
            rhs.tail<kStructureDofs>());
  }
  out->acceleration.resize(n);
  for (int i = 0; i < n; ++i) out->acceleration[i] = jac[i] * out->qdd + k.bias[i];
  out->structure_accel.assign(env.bodies.size(), Vector2d::Zero());
  for (std::size_t b = 0; b < env.bodies.size(); ++b) {
    const StructurePose& pose = out->structure[b];
    const Vector2d cg = pose.Point(env.bodies[b].centre);
    out->structure_accel[b] =
        StructureJacobian(env.bodies, out->structure, static_cast<int>(b), cg) * out->qdd +
        pose.bias - pose.rate * pose.rate * (cg - pose.origin);
  }
}

LumbarCell OccupantModel::LumbarLoadCell(const Evaluation& e) const {
  const Vector2d total = LumbarForce(e);  // the pelvis's on everything above, formulation frame
  LumbarCell cell;
  const double torque = lumbar_ >= 0 ? e.joint_torque[lumbar_] : 0.0;
  if (column_.empty()) {
    // The pin in the pelvis's axes.
    const Vector2d f = PitchMatrix(e.angle[0]).transpose() * total;
    cell.fx = f.x();
    cell.fz = f.y();
    cell.my = torque;
    return cell;
  }
  // In the column's base axes (f, u): the column carries −top_force to the thorax; what else
  // reaches it (a human's shear, held off the column) acts at the top node.
  const Matrix2d to_base = (PitchMatrix(e.angle[0]) * column_axes_).transpose();  // orthogonal
  const Vector2d f = to_base * total;
  const Vector2d other = f + e.spine.top_force;
  cell.fx = f.x();
  cell.fz = -f.y();  // z down: tension positive
  cell.my = e.spine.CellMy() + torque + (e.spine.top.x() * other.y() - e.spine.top.y() * other.x());
  return cell;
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
  const std::vector<StructurePose> pose = StructurePlacement(q, qd);
  for (std::size_t b = 0; b < pose.size(); ++b) {
    const StructureBody& body = environment_.bodies[b];
    const Vector2d v =
        pose[b].velocity + pose[b].rate * Perp(pose[b].Point(body.centre) - pose[b].origin);
    e += 0.5 * body.mass * v.squaredNorm() + 0.5 * body.inertia * pose[b].rate * pose[b].rate;
  }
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
    if (beyond > 0)
      e += beyond * beyond * beyond * (j.limit_quadratic / 3 + j.limit_cubic * beyond / 4);
  }
  if (!column_.empty()) e += Column(q).energy;
  const Environment& env = environment_;
  const std::vector<StructurePose> pose = StructurePlacement(q, VectorQ::Zero());
  const Vector2d g_structure = sled.structure_load - sled.structure_pseudo;
  for (std::size_t b = 0; b < pose.size(); ++b) {
    const StructureBody& body = env.bodies[b];
    e -= body.mass * g_structure.dot(pose[b].Point(body.centre));
    e += StructureEnergy(body.law, q[kStructureBase + b]);
  }
  if (!options_.contacts) return e;
  for (const PlaneContact& pc : env.contacts) {
    const Surface& sf = env.surfaces[pc.surface];
    const ContactEllipse& el = segments_[pc.segment].ellipses[pc.ellipse];
    const int i = pc.segment;
    const Matrix2d r_seg = PitchMatrix(k.theta[i]);
    const Vector2d centre = k.pos[i] + r_seg * Xz(el.centre);
    const Matrix2d r_el = r_seg * PitchMatrix(el.pitch);
    const double depth = FaceContact(FaceNow(sf, pose), centre, r_el, el.a, el.c).depth;
    if (depth > 0) e += sf.law.Energy(depth);
  }
  for (const SphereContact& sc : env.sphere_contacts) {
    const Vector2d pa = k.pos[sc.segment_a] + PitchMatrix(k.theta[sc.segment_a]) * Xz(sc.centre_a);
    const Vector2d pb = k.pos[sc.segment_b] + PitchMatrix(k.theta[sc.segment_b]) * Xz(sc.centre_b);
    e += sc.law.Energy(sphere_reach_[&sc - env.sphere_contacts.data()] - (pa - pb).norm());
  }
  for (const Belt& belt : env.belts) {
    const Vector2d p = k.pos[belt.segment] + PitchMatrix(k.theta[belt.segment]) * Xz(belt.point);
    const Vector2d anchor = belt.body >= 0 ? pose[belt.body].Point(belt.anchor) : belt.anchor;
    e += belt.law.Energy((p - anchor).norm() - belt.rest_length);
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
  const std::vector<StructurePose> pose = StructurePlacement(q, VectorQ::Zero());
  for (Belt& belt : environment_.belts) {
    const Vector2d p = k.pos[belt.segment] + PitchMatrix(k.theta[belt.segment]) * Xz(belt.point);
    const Vector2d anchor = belt.body >= 0 ? pose[belt.body].Point(belt.anchor) : belt.anchor;
    belt.rest_length = (p - anchor).norm() + slack;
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
