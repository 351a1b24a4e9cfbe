#include "io/lsdyna.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <map>

#include "io/text.hpp"
#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel {
namespace {

double Factor(const std::string& name, Quantity q, const char* what) {
  const std::optional<Unit> u = ParseUnit(name);
  if (!u || u->quantity != q)
    throw Error(std::string("units: the ") + what + " unit must be one of " + UnitNames(q) +
                ", got '" + name + "'");
  return u->to_si;
}

// The samples kept: times must increase; a time equal to the one before is LS-DYNA writing
// the same state twice (a restart, the last state) and the first is kept.
std::vector<std::size_t> Kept(const std::vector<double>& times, const std::string& source,
                              const char* what, std::vector<std::string>* warnings) {
  std::vector<std::size_t> kept;
  std::size_t repeated = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!std::isfinite(times[k]))
      throw Error(source, 0,
                  std::string(what) + " time " + std::to_string(k + 1) + " is not a number");
    if (!kept.empty() && times[k] <= times[kept.back()]) {
      if (times[k] == times[kept.back()]) {
        ++repeated;
        continue;
      }
      throw Error(source, 0,
                  std::string(what) + " times go backwards at state " + std::to_string(k + 1));
    }
    kept.push_back(k);
  }
  if (repeated > 0)
    warnings->push_back(source + ": " + std::to_string(repeated) + " " + what +
                        " state(s) repeat the time before them; the first of each is used");
  return kept;
}

std::string Num(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

std::string UniqueName(std::string name, std::int64_t id, std::map<std::string, int>* used) {
  if ((*used)[name]++ > 0) name += "#" + std::to_string(id);
  return name;
}

}  // namespace

std::string LsDynaUnits::Name() const { return length + "-" + time + "-" + mass; }

LsDynaUnits MakeLsDynaUnits(const std::string& length, const std::string& time,
                            const std::string& mass) {
  LsDynaUnits u;
  u.length = length;
  u.time = time;
  u.mass = mass;
  u.metres = Factor(length, Quantity::kLength, "length");
  u.seconds = Factor(time, Quantity::kTime, "time");
  u.kilograms = Factor(mass, Quantity::kMass, "mass");
  return u;
}

LsDynaUnits ParseLsDynaUnits(std::string_view text) {
  const std::vector<std::string_view> parts = Split(Trim(text), '-');
  if (parts.size() != 3)
    throw Error(
        "units must be LENGTH-TIME-MASS (e.g. mm-ms-kg, mm-s-tonne, m-s-kg) or { length, "
        "time, mass }, got '" +
        std::string(text) + "'");
  return MakeLsDynaUnits(std::string(Trim(parts[0])), std::string(Trim(parts[1])),
                         std::string(Trim(parts[2])));
}

void ThrowLsDynaUnitsMissing(const std::string& file) {
  throw Error(file, 0,
              "an LS-DYNA file does not record its units; state the deck's units (units: "
              "mm-ms-kg beside the file in a scene, or --units mm-ms-kg)");
}

Run LsDynaRun(LsDynaHistory h, const LsDynaUnits& units, const std::string& source) {
  Run run;
  run.source = source;
  run.title = Trim(h.title).empty() ? source : std::string(Trim(h.title));
  run.point_frame = PointFrame::kGround;
  if (h.nodes.empty() && h.bodies.empty())
    throw Error(source, 0, "holds neither nodes (nodout) nor rigid bodies (rbdout)");
  std::map<std::string, int> used;
  if (!h.nodes.empty()) {
    const std::vector<std::size_t> kept = Kept(h.node_times, source, "node", &run.warnings);
    std::vector<double> t;
    for (std::size_t k : kept) t.push_back(h.node_times[k] * units.seconds);
    const auto base = TimeBase::Of(t);
    const bool all = kept.size() == h.node_times.size();
    for (LsDynaNode& n : h.nodes) {
      PointTrack p;
      p.name = UniqueName(n.legend.empty() ? std::to_string(n.id) : n.legend, n.id, &used);
      p.source = source + ": node " + std::to_string(n.id);
      p.time = base;
      if (n.position.size() != h.node_times.size())
        throw Error(source, 0,
                    "node " + std::to_string(n.id) + " has " + std::to_string(n.position.size()) +
                        " positions for " + std::to_string(h.node_times.size()) + " states");
      if (all) {
        p.positions = std::move(n.position);  // scaled in place: a binout's nodes are large
        for (Eigen::Vector3d& x : p.positions) x *= units.metres;
      } else {
        for (std::size_t k : kept) p.positions.push_back(n.position[k] * units.metres);
      }
      run.points.push_back(std::move(p));
    }
  }
  if (!h.bodies.empty()) {
    const std::vector<std::size_t> kept = Kept(h.body_times, source, "rigid body", &run.warnings);
    for (const LsDynaRigidBody& b : h.bodies) {
      SegmentTrack track;
      if (b.position.size() != h.body_times.size() || b.rows.size() != h.body_times.size())
        throw Error(source, 0,
                    "rigid body " + std::to_string(b.id) +
                        " has fewer positions or direction cosines than states");
      for (std::size_t k : kept) {
        const Eigen::Matrix3d r = b.rows[k].transpose();
        if (!r.allFinite() || std::abs(r.determinant() - 1) > 0.02 ||
            !(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 0.02))
          throw Error(source, 0,
                      "rigid body " + std::to_string(b.id) + " at time " + Num(h.body_times[k]) +
                          ": its direction cosines are not a rotation (rows not orthonormal "
                          "within 2 %)");
        Pose pose;
        pose.p = b.position[k] * units.metres;
        pose.q = Eigen::Quaterniond(r).normalized();
        track.times.push_back(h.body_times[k] * units.seconds);
        track.poses.push_back(pose);
      }
      const std::string name =
          UniqueName(b.legend.empty() ? "rb" + std::to_string(b.id) : b.legend, b.id, &used);
      run.poses.order.push_back(name);
      run.poses.segments[name] = std::move(track);
    }
  }
  return run;
}

}  // namespace crashreel
