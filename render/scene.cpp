#include "render/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

#include "sim/kinematics/error.hpp"

namespace crashreel::render {
namespace {

// The mesh vertices that lie furthest out along 98 directions: a small point set whose bounds
// under any rotation are within a few percent of the whole mesh's (the eight corners of the
// local box would overestimate long rotated segments by up to 70 %).
std::vector<Eigen::Vector3d> SupportPoints(const Mesh& mesh) {
  std::vector<char> used(mesh.positions.size(), 0);
  for (const auto& t : mesh.triangles)
    for (auto i : t) used[i] = 1;
  for (const auto& e : mesh.edges)
    for (auto i : e) used[i] = 1;
  std::vector<std::uint32_t> best;
  for (int a = -2; a <= 2; ++a)
    for (int b = -2; b <= 2; ++b)
      for (int c = -2; c <= 2; ++c) {
        if (std::max({std::abs(a), std::abs(b), std::abs(c)}) != 2) continue;
        const Eigen::Vector3f d(static_cast<float>(a), static_cast<float>(b),
                                static_cast<float>(c));
        float top = -1e30f;
        std::int64_t arg = -1;
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
          if (!used[i]) continue;
          const float v = d.dot(mesh.positions[i]);
          if (v > top) top = v, arg = static_cast<std::int64_t>(i);
        }
        if (arg >= 0) best.push_back(static_cast<std::uint32_t>(arg));
      }
  std::sort(best.begin(), best.end());
  best.erase(std::unique(best.begin(), best.end()), best.end());
  std::vector<Eigen::Vector3d> points;
  for (auto i : best) points.push_back(mesh.positions[i].cast<double>());
  return points;
}

}  // namespace

Pose Model::BodyPose(const Body& body, double t, Frame frame) const {
  // X_GroundSled, identity without a sled track (the sled then stands still).
  const Pose ground_sled = sled ? sled->Sample(t) : Pose{};
  Pose in_sled;  // X_SledGeometry, for bodies that ride the sled
  switch (body.anchor) {
    case Anchor::kSegment: {
      CRASHREEL_ASSERT(body.run <= compared.size());
      const SegmentTrack* track =
          (body.run == 0 ? poses : compared[body.run - 1]).Find(body.segment);
      CRASHREEL_ASSERT(track != nullptr);
      in_sled = track->Sample(t) * body.offset;
      break;
    }
    case Anchor::kSled:
      in_sled = body.offset;
      break;
    case Anchor::kGround:
      return frame == Frame::kGround ? body.offset : ground_sled.Inverse() * body.offset;
    case Anchor::kPoint: {
      CRASHREEL_ASSERT(body.point < points.size());
      const auto p = points[body.point].Sample(t);
      Pose at = body.offset;
      at.p += p.value_or(Eigen::Vector3d::Zero());
      if (points_frame == frame) return at;
      return frame == Frame::kGround ? ground_sled * at : ground_sled.Inverse() * at;
    }
  }
  return frame == Frame::kGround ? ground_sled * in_sled : in_sled;
}

bool Model::Shown(const Body& body, double t) const {
  return body.anchor != Anchor::kPoint || points.at(body.point).Sample(t).has_value();
}

void DeformMesh(const Model& model, const Deformable& deformable, const Mesh& base, double t,
                Mesh* out) {
  CRASHREEL_ASSERT(deformable.vertex_point.size() == base.positions.size());
  if (out->triangles.size() != base.triangles.size() || out->edges.size() != base.edges.size()) {
    out->triangles = base.triangles;
    out->edges = base.edges;
  }
  out->positions.resize(base.positions.size());
  for (std::size_t i = 0; i < base.positions.size(); ++i) {
    const std::uint32_t k = deformable.vertex_point[i];
    std::optional<Eigen::Vector3d> p;
    if (k != Deformable::kFixed) {
      CRASHREEL_ASSERT(k < model.points.size());
      p = model.points[k].Sample(t);
    }
    out->positions[i] = p ? p->cast<float>() : base.positions[i];
  }
}

DrawList BuildDrawList(const Model& model, double t, Frame frame, const Camera& camera,
                       const Style& style) {
  DrawList list;
  list.camera = camera;
  list.style = style;
  list.items.reserve(model.bodies.size());
  for (const Body& body : model.bodies) {
    if (!model.Shown(body, t)) continue;
    // Hidden-line edges are darkened so light colours stay visible on background-filled faces.
    const Eigen::Vector3f line_color = body.decoration || style.mode != Mode::kHiddenLine
                                           ? body.color
                                           : Eigen::Vector3f(0.7f * body.color);
    list.items.push_back({body.mesh, model.BodyPose(body, t, frame).Matrix().cast<float>(),
                          body.color, line_color, body.decoration, body.alpha});
  }
  for (const Trace& trace : model.traces)
    for (Polyline& line : TracePolylines(model, trace, t, frame))
      list.polylines.push_back(std::move(line));
  for (const ForceArrow& force : model.forces)
    if (auto arrow = ForceArrowAt(model, force, t, frame)) list.arrows.push_back(*arrow);
  for (const Belt& belt : model.belts)
    for (const Arrow& arrow : BeltArrows(model, belt, t, frame)) list.arrows.push_back(arrow);
  for (const Belt& belt : model.belts) {
    Band band = BeltBand(model, belt, t, frame);
    if (band.positions.size() < 4) continue;
    if (style.mode == Mode::kShaded) {
      list.bands.push_back(std::move(band));
      continue;
    }
    // Wireframe and hidden-line: the webbing's outline, its two edges joined at the ends.
    Polyline outline;
    for (std::size_t i = 0; i < band.positions.size(); i += 2)
      outline.points.push_back(band.positions[i]);
    for (std::size_t i = band.positions.size(); i >= 2; i -= 2)
      outline.points.push_back(band.positions[i - 1]);
    outline.points.push_back(band.positions[0]);
    outline.color = band.color;
    outline.width = 1;
    list.polylines.push_back(std::move(outline));
  }
  return list;
}

namespace {

// The samples about t: i and the weight w of sample i + 1; nothing outside the samples.
std::optional<std::pair<std::size_t, double>> Bracket(const TimeBase* time, double t) {
  if (!time || time->times.empty()) return std::nullopt;
  const std::vector<double>& times = time->times;
  if (t < times.front() || t > times.back()) return std::nullopt;
  if (times.size() == 1) return std::pair<std::size_t, double>{0, 0.0};
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const std::size_t k =
      it == times.end() ? times.size() - 1 : static_cast<std::size_t>(it - times.begin());
  const double span = times[k] - times[k - 1];
  return std::pair<std::size_t, double>{k - 1, span > 0 ? (t - times[k - 1]) / span : 1.0};
}

Pose AnchorPose(const Model& model, const BeltPoint& at, const Eigen::Vector3d& point, double t,
                Frame frame) {
  Body body;
  body.anchor = at.anchor;
  body.segment = at.segment;
  body.offset.p = point;
  return model.BodyPose(body, t, frame);
}

}  // namespace

std::optional<Arrow> ForceArrowAt(const Model& model, const ForceArrow& f, double t, Frame frame) {
  if (!(model.force_scale > 0)) return std::nullopt;
  const auto bracket = Bracket(f.time.get(), t);
  if (!bracket || f.force.size() != f.time->times.size()) return std::nullopt;
  const auto [i, w] = *bracket;
  const std::size_t j = std::min(i + 1, f.force.size() - 1);
  const double a = f.force[i], b = f.force[j];
  const double force = (1 - w) * a + w * b;
  if (!std::isfinite(force) || !(force > 0)) return std::nullopt;
  // A sample without force has no point or direction worth blending.
  auto blend = [&](const std::vector<Eigen::Vector3d>& v) -> Eigen::Vector3d {
    if (!(a > 0)) return v[j];
    if (!(b > 0)) return v[i];
    return (1 - w) * v[i] + w * v[j];
  };
  const bool sampled_points = f.points.size() == f.force.size();
  const bool sampled_directions = f.directions.size() == f.force.size();
  const Eigen::Vector3d point = sampled_points ? blend(f.points) : f.at.point;
  Eigen::Vector3d direction = sampled_directions ? blend(f.directions) : f.direction;
  if (!(direction.norm() > 1e-12) || !direction.allFinite() || !point.allFinite())
    return std::nullopt;
  direction.normalize();
  const Pose at = AnchorPose(model, f.at, point, t, frame);
  const Eigen::Vector3d d = at.q * direction * (force * model.force_scale);
  Arrow arrow;
  arrow.force = force;
  arrow.color = f.color;
  arrow.name = f.name;
  arrow.tail = (f.push ? at.p - d : at.p).cast<float>();
  arrow.tip = (f.push ? at.p : at.p + d).cast<float>();
  if (f.deflection.size() == f.force.size() && f.dent_lo.size() == f.force.size() &&
      f.dent_hi.size() == f.force.size()) {
    const double depth = (1 - w) * f.deflection[i] + w * f.deflection[j];
    const double lo = std::min(0.0, (1 - w) * f.dent_lo[i] + w * f.dent_lo[j]);
    const double hi = std::max(0.0, (1 - w) * f.dent_hi[i] + w * f.dent_hi[j]);
    // The surface's direction in the x-z plane of the point's frame, square to the force.
    Eigen::Vector3d along = direction.cross(Eigen::Vector3d::UnitY());
    if (depth > 0 && hi - lo > 0 && std::isfinite(depth + lo + hi) && along.norm() > 1e-9) {
      along = at.q * along.normalized();
      const Eigen::Vector3d n = at.q * direction;  // out of the surface, onto the segment
      const Eigen::Vector3d face = at.p + depth * n;
      arrow.deflection = depth;
      constexpr int kSteps = 16;
      for (int k = -kSteps; k <= kSteps; ++k) {
        const double end = k < 0 ? lo : hi;
        const double s = std::abs(end) * k / kSteps;
        const double in = end != 0 ? depth * (1 - (s / end) * (s / end)) : depth;
        arrow.dent.push_back((face + s * along - in * n).cast<float>());
      }
      arrow.dent.push_back(arrow.dent.front());  // the undeformed face, closing the outline
    }
  }
  return arrow;
}

std::vector<Arrow> BeltArrows(const Model& model, const Belt& belt, double t, Frame frame) {
  std::vector<Arrow> out;
  const std::size_t n = belt.path.size();
  if (!belt.arrows || !(model.force_scale > 0) || n < 2 || !belt.tension_time) return out;
  ForceArrow f;
  f.time = belt.tension_time;
  f.force = belt.tension;
  f.push = false;
  for (const std::size_t end : {std::size_t{0}, n - 1}) {
    const BeltPoint& anchor = belt.path[end];
    if (anchor.anchor == Anchor::kSegment) continue;  // the webbing's end on the body
    const BeltPoint& next = belt.path[end == 0 ? 1 : n - 2];
    const Eigen::Vector3d from = AnchorPose(model, anchor, anchor.point, t, frame).p;
    const Eigen::Vector3d to = AnchorPose(model, next, next.point, t, frame).p;
    if (!((to - from).norm() > 1e-12)) continue;
    // The direction in the frame the camera rides, the point fixed there at this instant.
    f.at.anchor = frame == Frame::kGround ? Anchor::kGround : Anchor::kSled;
    f.at.point = from;
    f.direction = (to - from).normalized();
    if (auto a = ForceArrowAt(model, f, t, frame)) out.push_back(*a);
  }
  return out;
}

Eigen::Vector3f BeltColor(const Belt& belt, double t) {
  if (!belt.tension_time || belt.tension.empty() || !(belt.tension_full > 0)) return belt.color;
  const std::vector<double>& times = belt.tension_time->times;
  const auto it = std::lower_bound(times.begin(), times.end(), t);
  double force;
  if (it == times.begin()) {
    force = belt.tension.front();
  } else if (it == times.end()) {
    force = belt.tension.back();
  } else {
    const auto k = static_cast<std::size_t>(it - times.begin());
    const double s = (t - times[k - 1]) / (times[k] - times[k - 1]);
    force = belt.tension[k - 1] + s * (belt.tension[k] - belt.tension[k - 1]);
  }
  if (!std::isfinite(force)) force = 0;
  const auto s = static_cast<float>(std::clamp(force / belt.tension_full, 0.0, 1.0));
  return (1 - s) * belt.color + s * Eigen::Vector3f(0.85f, 0.08f, 0.05f);
}

Band BeltBand(const Model& model, const Belt& belt, double t, Frame frame) {
  Band band;
  band.color = BeltColor(belt, t);
  const std::size_t n = belt.path.size();
  if (n < 2) return band;
  std::vector<Eigen::Vector3d> at(n), normal(n, Eigen::Vector3d::Zero());
  std::vector<bool> has_normal(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const BeltPoint& bp = belt.path[i];
    Body body;
    body.anchor = bp.anchor;
    body.segment = bp.segment;
    body.offset.p = bp.point;
    at[i] = model.BodyPose(body, t, frame).p;
    if (bp.anchor == Anchor::kSegment && bp.point.norm() > 1e-9) {
      body.offset.p.setZero();
      normal[i] = (at[i] - model.BodyPose(body, t, frame).p).normalized();
      has_normal[i] = true;
    }
  }
  // Anchors take the normal of the nearest body point along the path; a path without one lies
  // with its face to the sled's y axis.
  for (std::size_t i = 0; i < n; ++i) {
    if (has_normal[i]) continue;
    std::size_t best = n;
    for (std::size_t j = 0; j < n; ++j)
      if (has_normal[j] &&
          (best == n || (j > i ? j - i : i - j) < (best > i ? best - i : i - best)))
        best = j;
    if (best < n) {
      normal[i] = normal[best];
    } else {
      Body sled;  // the sled's y axis in `frame`
      sled.anchor = Anchor::kSled;
      normal[i] = model.BodyPose(sled, t, frame).q * Eigen::Vector3d::UnitY();
    }
  }
  const double half = belt.width / 2;
  Eigen::Vector3d previous_side = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d from = at[i > 0 ? i - 1 : 0], to = at[i + 1 < n ? i + 1 : n - 1];
    Eigen::Vector3d tangent = to - from;
    if (tangent.norm() < 1e-12) tangent = Eigen::Vector3d::UnitX();
    tangent.normalize();
    Eigen::Vector3d side = tangent.cross(normal[i]);
    // A normal along the path (the webbing leaving the body straight out) gives no side: take
    // the sled's y, then its x.
    for (const Eigen::Vector3d& fallback :
         {Eigen::Vector3d(Eigen::Vector3d::UnitY()), Eigen::Vector3d(Eigen::Vector3d::UnitX())})
      if (side.norm() < 1e-6) side = tangent.cross(fallback);
    side.normalize();
    if (i > 0 && side.dot(previous_side) < 0) side = -side;  // no twist between points
    previous_side = side;
    Eigen::Vector3d face = side.cross(tangent);
    if (face.dot(normal[i]) < 0) face = -face;
    for (double sign : {-1.0, 1.0}) {
      band.positions.push_back((at[i] + sign * half * side).cast<float>());
      band.normals.push_back(face.cast<float>());
    }
  }
  return band;
}

std::vector<Polyline> TracePolylines(const Model& model, const Trace& trace, double t,
                                     Frame frame) {
  const double from = trace.trail > 0 ? t - trace.trail : -1e300;
  std::vector<Polyline> lines(1);
  auto start_new = [&] {
    if (!lines.back().points.empty()) lines.emplace_back();
  };
  Body body;  // the traced point as a body without geometry, so it moves as bodies do
  body.anchor = trace.anchor;
  body.segment = trace.segment;
  body.point = trace.point;
  body.offset.p = trace.anchor == Anchor::kSegment ? trace.offset : Eigen::Vector3d::Zero();
  const std::vector<double>* times = nullptr;
  if (trace.anchor == Anchor::kSegment) {
    const SegmentTrack* track = model.poses.Find(trace.segment);
    CRASHREEL_ASSERT(track != nullptr);
    times = &track->times;
  } else {
    CRASHREEL_ASSERT(trace.point < model.points.size() && model.points[trace.point].time);
    times = &model.points[trace.point].time->times;
  }
  if (times->empty() || t < times->front()) return {};
  const auto add = [&](double at) {
    if (!model.Shown(body, at)) return start_new();
    lines.back().points.push_back(model.BodyPose(body, at, frame).p.cast<float>());
  };
  const auto first = std::lower_bound(times->begin(), times->end(), from);
  for (auto it = first; it != times->end() && *it < t; ++it) add(*it);
  add(t);
  std::vector<Polyline> out;
  for (Polyline& line : lines)
    if (line.points.size() >= 2) {
      line.color = trace.color;
      line.width = trace.width;
      out.push_back(std::move(line));
    }
  return out;
}

std::vector<Eigen::Vector3d> FramingPoints(const Model& model, const std::vector<Mesh>& meshes,
                                           TimeRange range, Frame frame, int samples) {
  CRASHREEL_ASSERT(samples >= 1);
  std::vector<double> times;
  for (int i = 0; i < samples; ++i)
    times.push_back(range.start + (range.end - range.start) * i / std::max(1, samples - 1));
  // The sampled instants of the tracks carry the extremes of the motion.
  auto add_track_times = [&](const SegmentTrack& track) {
    for (double t : track.times)
      if (range.Contains(t)) times.push_back(t);
  };
  for (const auto& [name, track] : model.poses.segments) add_track_times(track);
  if (!model.deformables.empty() && !model.points.empty())  // the nodes' own instants
    for (double t : model.points.front().time->times)
      if (range.Contains(t)) times.push_back(t);
  for (const PoseTrack& run : model.compared)
    for (const auto& [name, track] : run.segments) add_track_times(track);
  if (model.sled) add_track_times(*model.sled);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  // Keep the cost bounded on long, finely sampled runs.
  if (times.size() > static_cast<std::size_t>(2 * samples)) {
    std::vector<double> thinned;
    const double step = static_cast<double>(times.size() - 1) / (2 * samples - 1);
    for (int i = 0; i < 2 * samples; ++i)
      thinned.push_back(times[static_cast<std::size_t>(std::lround(i * step))]);
    times.swap(thinned);
  }

  std::vector<Eigen::Vector3d> points;
  std::map<std::size_t, std::vector<Eigen::Vector3d>> support;
  auto moves = [&](const Body& body) {
    return body.anchor == Anchor::kSegment || body.anchor == Anchor::kPoint ||
           (model.sled && (body.anchor == Anchor::kSled) == (frame == Frame::kGround));
  };
  // Thousands of moving bodies (an LS-DYNA binout's nodes drawn as points) would make this
  // bodies x 98 x instants points: above kBudget the moving bodies are placed at fewer
  // instants, evenly spread with the first and the last kept (scenes of a few dozen bodies
  // stay far below it and keep every instant).
  constexpr std::size_t kBudget = 2'000'000;
  std::size_t moving = 0;
  for (const Body& body : model.bodies) moving += !body.decoration && moves(body);
  std::vector<std::size_t> used(times.size());
  for (std::size_t i = 0; i < used.size(); ++i) used[i] = i;
  if (moving > 0 && moving * 98 * times.size() > kBudget) {
    const std::size_t n = std::max<std::size_t>(2, kBudget / (moving * 98));
    if (n < times.size()) {
      used.clear();
      for (std::size_t i = 0; i < n; ++i)
        used.push_back(static_cast<std::size_t>(
            std::lround(static_cast<double>(i) * static_cast<double>(times.size() - 1) /
                        static_cast<double>(n - 1))));
    }
  }
  // Deformable meshes: re-shaped at up to 24 of those instants (their support points cost
  // 98 x vertices each time).
  std::map<std::size_t, const Deformable*> deformable;
  for (const Deformable& d : model.deformables) deformable[d.mesh] = &d;
  std::vector<std::size_t> deform_used = used;
  if (deform_used.size() > 24) {
    std::vector<std::size_t> fewer;
    for (std::size_t i = 0; i < 24; ++i)
      fewer.push_back(used[static_cast<std::size_t>(
          std::lround(static_cast<double>(i) * static_cast<double>(used.size() - 1) / 23.0))]);
    deform_used.swap(fewer);
  }
  Mesh deformed;
  for (const Body& body : model.bodies) {
    if (body.decoration) continue;
    if (const auto d = deformable.find(body.mesh); d != deformable.end()) {
      for (std::size_t j : deform_used) {
        const double t = times[j];
        DeformMesh(model, *d->second, meshes.at(body.mesh), t, &deformed);
        const Pose x = model.BodyPose(body, t, frame);
        for (const Eigen::Vector3d& r : SupportPoints(deformed)) points.push_back(x * r);
      }
      continue;
    }
    auto [it, inserted] = support.try_emplace(body.mesh);
    if (inserted) it->second = SupportPoints(meshes.at(body.mesh));
    const std::vector<Eigen::Vector3d>& hull = it->second;
    if (hull.empty()) continue;
    const std::size_t n = moves(body) ? used.size() : 1;
    for (std::size_t j = 0; j < n; ++j) {
      const double t = times[moves(body) ? used[j] : j];
      if (!model.Shown(body, t)) continue;
      const Pose x = model.BodyPose(body, t, frame);
      for (const Eigen::Vector3d& r : hull) points.push_back(x * r);
    }
  }
  return points;
}

}  // namespace crashreel::render
