#include "io/sim_config.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include "io/channels_csv.hpp"
#include "io/internal/yaml_reader.hpp"
#include "io/pose_csv.hpp"
#include "io/text.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel {
namespace {

using namespace dynamics;

constexpr double kLbPerIn = kPoundForce / kInch;
constexpr double kLbPerIn3 = kPoundForce / (kInch * kInch * kInch);
constexpr double kInLb = kPoundForce * kInch;  // N·m

using ConfigReader = YamlReader;
int Line(const YAML::Node& node) { return YamlReader::Line(node); }

// A measured force-deflection table, [[deflection_in, force_lb], ...] (`what` names the pair):
// deflections increasing from above zero, forces not falling (a falling branch would be a
// failure the law does not model), both within bounds that keep the law's arithmetic finite.
void ReadForceTable(const ConfigReader& r, const YAML::Node& v, const std::string& name,
                    const std::string& what, ForceLaw* law) {
  if (!v.IsSequence() || v.size() < 1) r.Fail(v, name + " must be a list of [" + what + "] points");
  law->kind = ForceLaw::Kind::kTable;
  law->table_x.clear();
  law->table_f.clear();
  for (const auto& point : v) {
    r.Vector<2>(point, name, "[" + what + "]");
    const double x = r.Within(point[0], name + " deflection", 1e-3, 100) * kInch;
    const double f = r.Within(point[1], name + " force", 0, 1e6) * kPoundForce;
    if (!law->table_x.empty() && !(x > law->table_x.back()))
      r.Fail(point, name + ": deflections must increase (this one is not beyond the last)");
    if (!law->table_f.empty() && f < law->table_f.back())
      r.Fail(point, name +
                        ": forces must not fall (a falling branch is a failure the law does "
                        "not model)");
    law->table_x.push_back(x);
    law->table_f.push_back(f);
  }
}

// A contact law and its damping; keys not given keep those of `c` (the default) while the law
// stays of the default's kind; a change of kind starts the law afresh (and needs its constants).
// Sphere contacts between segments have no friction: `friction` is refused for them.
CushionConfig ReadContact(const ConfigReader& r, const YAML::Node& node, const std::string& where,
                          CushionConfig c, bool has_friction = true) {
  // The law's kind: the one named, else the default's (a default table stays a table).
  std::string law = c.law.kind == ForceLaw::Kind::kTable ? "table" : "polynomial";
  if (node.IsMap() && node["law"])
    law = r.OneOf(node["law"], where + " law", {"polynomial", "exponential", "table"});
  const bool exponential = law == "exponential", table = law == "table";
  const ForceLaw::Kind kind = exponential ? ForceLaw::Kind::kExponential
                              : table     ? ForceLaw::Kind::kTable
                                          : ForceLaw::Kind::kPolynomial;
  const bool same_kind = kind == c.law.kind;
  ForceLaw f;
  if (same_kind) f = c.law;
  f.kind = kind;
  Damping d = c.damping;
  if (exponential && !same_kind) d.hysteresis = 0;
  bool has_a = false, has_b = false, has_k1 = false, has_table = false;
  r.ForEach(node, where,
            {"law", "A_lb", "B_per_in", "C0_lb_s_in", "k1_lb_in", "k3_lb_in3", "table_in_lb",
             "restitution", "c_lb_s_in", "friction"},
            [&](const std::string& key, const YAML::Node& v) {
              const bool exp_key = key == "A_lb" || key == "B_per_in" || key == "C0_lb_s_in";
              const bool poly_key = key == "k1_lb_in" || key == "k3_lb_in3";
              const bool viscous_key = key == "c_lb_s_in";
              const bool table_key = key == "table_in_lb";
              if ((exp_key && !exponential) || (poly_key && law != "polynomial") ||
                  (viscous_key && exponential) || (table_key && !table))
                r.Fail(v, key + " does not apply to the " + law + " law");
              if (table_key) {
                ReadForceTable(r, v, where + " table_in_lb", "deflection_in, force_lb", &f);
                has_table = true;
              }
              if (key == "friction" && !has_friction)
                r.Fail(v, "friction does not apply to " + where +
                              " (a contact between segments has no friction)");
              if (key == "A_lb") f.A = r.Positive(v, key) * kPoundForce, has_a = true;
              if (key == "B_per_in") f.B = r.Positive(v, key) / kInch, has_b = true;
              if (key == "C0_lb_s_in") d.viscous = r.NonNegative(v, key) * kPoundForce / kInch;
              if (key == "k1_lb_in") f.k1 = r.Positive(v, key) * kPoundForce / kInch, has_k1 = true;
              if (key == "k3_lb_in3")
                f.k3 = r.NonNegative(v, key) * kPoundForce / (kInch * kInch * kInch);
              if (key == "c_lb_s_in") d.viscous = r.NonNegative(v, key) * kPoundForce / kInch;
              if (key == "restitution") {
                const double e = r.Within(v, key, 0, 1);
                d.hysteresis = 1 - e * e;
              }
              if (key == "friction") c.friction = r.Within(v, key, 0, 2);
            });
  if (exponential && !same_kind && (!has_a || !has_b))
    r.Fail(node, "the exponential law needs A_lb and B_per_in");
  if (law == "polynomial" && !same_kind && !has_k1)
    r.Fail(node, "the polynomial law needs k1_lb_in");
  if (table && !same_kind && !has_table)
    r.Fail(node, "the table law needs table_in_lb ([[deflection_in, force_lb], ...])");
  c.law = f;
  c.damping = d;
  return c;
}

Restraint RestraintType(const ConfigReader& r, const YAML::Node& node, const std::string& key) {
  const std::string s = r.OneOf(node, key, {"none", "lap", "lap-shoulder"});
  return s == "none" ? Restraint::kNone : s == "lap" ? Restraint::kLap : Restraint::kLapShoulder;
}

// One strap: its anchor (sled frame, inches) and its law, polynomial (stiffness_lb_in,
// k3_lb_in3) or the webbing's measured table (table_in_lb: [[elongation_in, tension_lb], ...]).
void ReadBelt(const ConfigReader& r, const YAML::Node& node, const std::string& where,
              Eigen::Vector2d* anchor, ForceLaw* law) {
  const bool table = node.IsMap() && node["table_in_lb"];
  if (table && (node["stiffness_lb_in"] || node["k3_lb_in3"]))
    r.Fail(node["table_in_lb"],
           where + " takes table_in_lb or stiffness_lb_in and k3_lb_in3, not both");
  if (!table) law->kind = ForceLaw::Kind::kPolynomial;
  r.ForEach(node, where, {"anchor_in", "stiffness_lb_in", "k3_lb_in3", "table_in_lb"},
            [&](const std::string& key, const YAML::Node& v) {
              const std::string name = where + " " + key;
              if (key == "table_in_lb")
                ReadForceTable(r, v, name, "elongation_in, tension_lb", law);
              if (key == "anchor_in") {
                r.Vector<2>(v, name, "[x, z] (inches, x forward, z down)");
                *anchor = Eigen::Vector2d(r.Within(v[0], name + " x", -100, 100),
                                          r.Within(v[1], name + " z", -100, 100)) *
                          kInch;
              }
              if (key == "stiffness_lb_in") law->k1 = r.Positive(v, name) * kLbPerIn;
              if (key == "k3_lb_in3") law->k3 = r.NonNegative(v, name) * kLbPerIn3;
            });
}

// `restraint: lap` or a map of the belt settings; `*slack` is set to the slack_in node if given.
void ReadRestraint(const ConfigReader& r, const YAML::Node& node, SimulationConfig* c,
                   std::optional<YAML::Node>* slack) {
  if (node.IsScalar()) {
    c->restraint = RestraintType(r, node, "restraint");
    return;
  }
  if (!node.IsMap()) r.Fail(node, "restraint must be none, lap, lap-shoulder or a map with a type");
  if (!node["type"]) r.Fail(node, "restraint needs a type (none, lap or lap-shoulder)");
  c->restraint = RestraintType(r, node["type"], "restraint type");
  r.ForEach(node, "restraint", {"type", "slack_in", "lap", "shoulder", "restitution", "c_lb_s_in"},
            [&](const std::string& key, const YAML::Node& v) {
              if (key == "type") return;
              if (c->restraint == Restraint::kNone)
                r.Fail(v, "restraint " + key + " does not apply to type none (no belt)");
              if (key == "shoulder" && c->restraint != Restraint::kLapShoulder)
                r.Fail(v, "restraint shoulder needs type lap-shoulder (the type is lap)");
              if (key == "slack_in") {
                c->belt_slack = r.Within(v, "restraint slack_in", 0, 12) * kInch;
                slack->emplace(v);
              }
              if (key == "lap") ReadBelt(r, v, "restraint lap", &c->lap_anchor, &c->lap_law);
              if (key == "shoulder")
                ReadBelt(r, v, "restraint shoulder", &c->shoulder_anchor, &c->shoulder_law);
              if (key == "restitution") {
                const double e = r.Within(v, "restraint restitution", 0, 1);
                c->belt_damping.hysteresis = 1 - e * e;
              }
              if (key == "c_lb_s_in")
                c->belt_damping.viscous = r.NonNegative(v, "restraint c_lb_s_in") * kLbPerIn;
            });
}

// A point of the sled frame (inches, x forward, z down), |x|, |z| <= 100.
Eigen::Vector2d ReadPoint(const ConfigReader& r, const YAML::Node& v, const std::string& name) {
  r.Vector<2>(v, name, "[x, z] (inches, x forward, z down)");
  return Eigen::Vector2d(r.Within(v[0], name + " x", -100, 100),
                         r.Within(v[1], name + " z", -100, 100)) *
         kInch;
}

// The energy-absorbing seat: its stroke law (a constant force or a table of [stroke, force]
// points), stroke limit and direction, the stroking bucket's weight, mass centre and inertia,
// and the bucket's rotation (a stiffness about a pivot). The law, the limit and the weight are
// required: a seat's absorber is its own.
void ReadAbsorber(const ConfigReader& r, const YAML::Node& node, EnergyAbsorberConfig* ea) {
  const std::string where = "seat absorber";
  ea->enabled = true;
  bool has_law = false, has_limit = false, has_weight = false;
  r.ForEach(node, where,
            {"force_lb", "law", "stroke_limit_in", "direction_deg", "weight_lb", "centre_in",
             "Iyy_lb_s2_in", "pivot_in", "rotational_stiffness_in_lb_deg",
             "rotational_damping_in_lb_s_deg", "bottoming_lb_in"},
            [&](const std::string& key, const YAML::Node& v) {
              const std::string k = where + " " + key;
              if (key == "force_lb" || key == "law") {
                if (has_law) r.Fail(v, where + " takes force_lb or law, not both");
                has_law = true;
              }
              if (key == "force_lb") {
                ea->stroke = {0};
                ea->force = {r.Positive(v, k) * kPoundForce};
              }
              if (key == "law") {
                if (!v.IsSequence() || v.size() < 1)
                  r.Fail(v, k + " must be a list of [stroke_in, force_lb] points");
                ea->stroke.clear();
                ea->force.clear();
                for (const auto& point : v) {
                  r.Vector<2>(point, k, "[stroke_in, force_lb]");
                  const double x = r.NonNegative(point[0], k + " stroke_in") * kInch;
                  if (!ea->stroke.empty() && !(x > ea->stroke.back()))
                    r.Fail(point, k + " strokes must increase");
                  ea->stroke.push_back(x);
                  ea->force.push_back(r.NonNegative(point[1], k + " force_lb") * kPoundForce);
                }
              }
              if (key == "stroke_limit_in") {
                ea->stroke_limit = r.Within(v, k, 0.1, 40) * kInch;
                has_limit = true;
              }
              if (key == "direction_deg") {
                const double a = r.Within(v, k, -90, 90) * kDegToRad;
                ea->direction = Eigen::Vector2d(std::sin(a), std::cos(a));
              }
              if (key == "weight_lb") {
                ea->mass = r.Positive(v, k) * kPoundMass;
                has_weight = true;
              }
              if (key == "centre_in") ea->centre = ReadPoint(r, v, k);
              if (key == "Iyy_lb_s2_in") ea->inertia = r.Positive(v, k) * kSlugInch2;
              if (key == "pivot_in") ea->pivot = ReadPoint(r, v, k);
              if (key == "rotational_stiffness_in_lb_deg")
                ea->rotational_stiffness = r.NonNegative(v, k) * kInLb / kDegToRad;
              if (key == "rotational_damping_in_lb_s_deg")
                ea->rotational_damping = r.NonNegative(v, k) * kInLb / kDegToRad;
              if (key == "bottoming_lb_in") ea->bottoming_stiffness = r.Positive(v, k) * kLbPerIn;
            });
  if (!has_law) r.Fail(node, where + " needs force_lb or law (the absorber's force-stroke law)");
  if (!has_limit) r.Fail(node, where + " needs stroke_limit_in");
  if (!has_weight) r.Fail(node, where + " needs weight_lb (the stroking bucket)");
  if (ea->inertia == 0) {
    // A bucket without its inertia given: a 19 in by 26 in plate's about its centre.
    ea->inertia = ea->mass * (std::pow(19 * kInch, 2) + std::pow(26 * kInch, 2)) / 12;
  }
}

// A seat back breaking over about its base: the breakover torque (required), the fold limit
// and the back's weight, mass centre and inertia.
void ReadBreakover(const ConfigReader& r, const YAML::Node& node, const std::string& where,
                   BreakoverConfig* b) {
  b->enabled = true;
  bool has_torque = false;
  r.ForEach(node, where,
            {"torque_in_lb", "fold_limit_deg", "weight_lb", "centre_in", "Iyy_lb_s2_in"},
            [&](const std::string& key, const YAML::Node& v) {
              const std::string k = where + " " + key;
              if (key == "torque_in_lb") {
                b->torque = r.Positive(v, k) * kInLb;
                has_torque = true;
              }
              if (key == "fold_limit_deg") b->fold_limit = r.Within(v, k, 1, 150) * kDegToRad;
              if (key == "weight_lb") b->mass = r.Positive(v, k) * kPoundMass;
              if (key == "centre_in") b->centre = ReadPoint(r, v, k);
              if (key == "Iyy_lb_s2_in") b->inertia = r.Positive(v, k) * kSlugInch2;
            });
  if (!has_torque) r.Fail(node, where + " needs torque_in_lb (the breakover torque)");
  // Without mass the back's coordinate has no inertia and the solver holds it still: a back
  // that cannot move, whatever the torque (found drawing one).
  if (!(b->mass > 0))
    r.Fail(node, where +
                     " needs weight_lb (a massless back cannot turn; centre_in and Iyy_lb_s2_in "
                     "place its mass)");
}

void ReadSeat(const ConfigReader& r, const YAML::Node& node, SimulationConfig* c) {
  r.ForEach(node, "seat", {"pan", "back", "floor", "knees", "absorber", "breakover"},
            [&](const std::string& key, const YAML::Node& v) {
              if (key == "pan") c->pan = ReadContact(r, v, "seat pan", c->pan);
              if (key == "back") c->back = ReadContact(r, v, "seat back", c->back);
              if (key == "floor") c->floor = ReadContact(r, v, "seat floor", c->floor);
              if (key == "knees")
                c->knee_contact = ReadContact(r, v, "seat knees", c->knee_contact, false);
              if (key == "absorber") ReadAbsorber(r, v, &c->absorber);
              if (key == "breakover") ReadBreakover(r, v, "seat breakover", &c->back_breakover);
            });
}

// The occupant's segments and joints by segment name; a plural side-less name (thighs,
// lower_legs, upper_arms, forearms) sets both sides and is applied before the one-side names,
// whatever the order in the file, so `right_thigh` refines `thighs`.
class OccupantReader {
 public:
  OccupantReader(const ConfigReader& r, SimulationConfig* c) : r_(r), c_(*c) {
    // The both-sides names first: a side-less slip ("thigh") suggests "thighs".
    names_.assign(kBoth.begin(), kBoth.end());
    for (const SegmentData& s : c_.occupant) names_.push_back(s.name);
  }

  // `occupant: hybrid2-50th`, or a map: `model` (the default gebod-50th-male), then changes of
  // its segments and joints.
  void Read(const YAML::Node& node) {
    if (node.IsScalar()) {
      Model(node);
      return;
    }
    if (node.IsMap() && node["model"]) Model(node["model"]);
    r_.ForEach(node, "occupant", {"model", "segments", "joints"},
               [&](const std::string& key, const YAML::Node& v) {
                 if (key == "segments") ReadSegments(v);
                 if (key == "joints") ReadJoints(v);
               });
  }

 private:
  static constexpr std::array<std::string_view, 4> kBoth = {"thighs", "lower_legs", "upper_arms",
                                                            "forearms"};

  void Model(const YAML::Node& node) {
    std::vector<std::string_view> names;
    for (const std::string& n : OccupantNames()) names.push_back(n);
    c_.occupant_name = r_.OneOf(node, "occupant model", names);
    c_.occupant = OccupantNamed(c_.occupant_name);
  }

  struct Entry {
    std::string name;
    YAML::Node key, value;
  };
  // The entries of a by-name map, both-sides names first.
  std::vector<Entry> Entries(const YAML::Node& node, const std::string& where) const {
    std::vector<Entry> both, one;
    r_.ForEach(node, where, names_, [&](const std::string& key, const YAML::Node& v) {
      YAML::Node key_node;
      for (const auto& entry : node)
        if (entry.first.Scalar() == key) key_node = entry.first;
      (IsOneOf(key, kBoth) ? both : one).push_back({key, key_node, v});
    });
    both.insert(both.end(), one.begin(), one.end());
    return both;
  }

  std::vector<SegmentData*> Targets(const std::string& name) {
    std::vector<std::string> names = {name};
    if (IsOneOf(name, kBoth)) {
      const std::string singular = name.substr(0, name.size() - 1);
      names = {"right_" + singular, "left_" + singular};
    }
    std::vector<SegmentData*> out;
    for (const std::string& n : names)
      for (SegmentData& s : c_.occupant)
        if (s.name == n) out.push_back(&s);
    return out;
  }

  void ReadSegments(const YAML::Node& node) {
    for (const auto& [name, key_node, v] : Entries(node, "occupant segments")) {
      const std::string where = "occupant segment " + name;
      // Outside the lambda: clang 14 cannot capture a structured binding.
      const std::vector<SegmentData*> targets = Targets(name);
      r_.ForEach(v, where, {"weight_lb", "Iyy_lb_s2_in"},
                 [&](const std::string& key, const YAML::Node& n) {
                   const double x = r_.Positive(n, where + " " + key);
                   for (SegmentData* s : targets) {
                     if (key == "weight_lb") s->mass = x * kPoundMass;
                     if (key == "Iyy_lb_s2_in") s->inertia(1, 1) = x * kSlugInch2;
                   }
                 });
    }
  }

  // The relative pitch of a joint in the seated posture (rad).
  double SeatedAngle(const SegmentData& s) const {
    return c_.posture.pitch.at(s.name) - c_.posture.pitch.at(s.parent);
  }

  void ReadJoints(const YAML::Node& node) {
    for (const auto& [name, key_node, v] : Entries(node, "occupant joints")) {
      const std::string where = "occupant joint " + name;
      const std::vector<SegmentData*> targets = Targets(name);
      if (targets.front()->parent.empty())
        r_.Fail(key_node, name +
                              " has no joint (a joint is named by its child segment: "
                              "upper_torso is the lumbar joint)");
      bool has_range = false, has_range_quadratic = false;
      r_.ForEach(v, where,
                 {"linear_in_lb_deg", "quadratic_in_lb_deg2", "stop_deg", "viscous_in_lb_s_deg",
                  "dissipation", "range_deg", "range_quadratic_in_lb_deg2",
                  "range_cubic_in_lb_deg3", "friction_in_lb"},
                 [&](const std::string& key, const YAML::Node& n) {
                   const std::string k = where + " " + key;
                   if (key == "range_deg") {
                     has_range = true;
                     r_.Vector<2>(n, k, "[low, high] (deg)");
                     const double low = r_.Within(n[0], k + " low", -180, 180);
                     const double high = r_.Within(n[1], k + " high", -180, 180);
                     if (!(low < high))
                       r_.Fail(n, k + " low must be below high, got [" + n[0].Scalar() + ", " +
                                      n[1].Scalar() + "]");
                     for (SegmentData* s : targets) {
                       const double seated = SeatedAngle(*s) / kDegToRad;
                       if (seated < low || seated > high) {
                         char buffer[32];
                         std::snprintf(buffer, sizeof buffer, "%.1f", seated);
                         r_.Fail(n, k + " must contain the seated posture's angle of " + s->name +
                                        " (" + buffer + " deg)");
                       }
                       s->joint.limit_low = low * kDegToRad;
                       s->joint.limit_high = high * kDegToRad;
                     }
                     return;
                   }
                   double x = 0;
                   if (key == "stop_deg") x = r_.Within(n, k, 0, 180) * kDegToRad;
                   if (key == "dissipation") x = r_.Within(n, k, 0, 1);
                   if (key == "linear_in_lb_deg" || key == "viscous_in_lb_s_deg")
                     x = r_.NonNegative(n, k) * kInLb / kDegToRad;
                   if (key == "quadratic_in_lb_deg2" || key == "range_quadratic_in_lb_deg2")
                     x = r_.NonNegative(n, k) * kInLb / (kDegToRad * kDegToRad);
                   if (key == "range_cubic_in_lb_deg3")
                     x = r_.NonNegative(n, k) * kInLb / (kDegToRad * kDegToRad * kDegToRad);
                   if (key == "friction_in_lb") x = r_.NonNegative(n, k) * kInLb;
                   if (key == "range_quadratic_in_lb_deg2" || key == "range_cubic_in_lb_deg3")
                     has_range_quadratic = true;
                   for (SegmentData* s : targets) {
                     JointResistance& j = s->joint;
                     if (key == "linear_in_lb_deg") j.linear = x;
                     if (key == "quadratic_in_lb_deg2") j.quadratic = x;
                     if (key == "stop_deg") j.stop = x;
                     if (key == "viscous_in_lb_s_deg") j.viscous = x;
                     if (key == "dissipation") j.dissipation = x;
                     if (key == "range_quadratic_in_lb_deg2") j.limit_quadratic = x;
                     if (key == "range_cubic_in_lb_deg3") j.limit_cubic = x;
                     if (key == "friction_in_lb") j.friction = x;
                   }
                 });
      if (has_range && !has_range_quadratic)
        for (SegmentData* s : targets)
          if (s->joint.limit_quadratic == 0 && s->joint.limit_cubic == 0)
            r_.Fail(v, where +
                           " range_deg needs range_quadratic_in_lb_deg2 or range_cubic_in_lb_deg3 "
                           "(" +
                           s->name + " has no anatomical stop by default)");
    }
  }

  const ConfigReader& r_;
  SimulationConfig& c_;
  std::vector<std::string_view> names_;
};

// A measured or designed pulse: a channel CSV (io/channels_csv.hpp) beside the config with a
// time column and one acceleration channel, deceleration positive (e.g. time_ms,decel_g).
Pulse TablePulse(const ConfigReader& r, const YAML::Node& node, const std::string& config) {
  if (!node.IsScalar()) r.Fail(node, "pulse table must be a CSV file name");
  std::filesystem::path file = node.Scalar();
  if (file.is_relative()) file = std::filesystem::path(config).parent_path() / file;
  const ChannelTable table = ReadChannelsCsv(file);
  std::vector<const crashreel::Channel*> accelerations;
  for (const auto& ch : table.channels)
    if (ch.quantity == Quantity::kAcceleration) accelerations.push_back(&ch);
  if (accelerations.size() != 1)
    r.Fail(node, file.string() +
                     " must hold one acceleration channel (deceleration positive, "
                     "e.g. decel_g), found " +
                     std::to_string(accelerations.size()));
  if (table.times().front() < 0) r.Fail(node, file.string() + " starts before t = 0");
  return Pulse(table.times(), accelerations[0]->values);
}

// A starting posture from a pose CSV (io/pose_csv.hpp, the format of
// assets/postures/seated.csv), beside the config: the first sample of each of the occupant's
// segments, which must be a pure pitch (the model is planar) and placed where the joint chain
// puts it from the lower torso and the pitches (within 1 mm), so that the file shows what runs.
Posture ReadPosture(const ConfigReader& r, const YAML::Node& node, const std::string& config,
                    const std::vector<SegmentData>& occupant) {
  if (!node.IsScalar()) r.Fail(node, "posture must be a pose CSV file name");
  std::filesystem::path file = node.Scalar();
  if (file.is_relative()) file = std::filesystem::path(config).parent_path() / file;
  const std::string text = ReadTextFile(file.string());
  const PoseTrack track = ParsePoseCsv(text, file.string());
  // The line of a segment's first row, for messages.
  auto line_of = [&](const std::string& segment) {
    int found = 0, column = -1;
    ForEachCsvRow(text, file.string(), [&](int line, const std::vector<std::string_view>& fields) {
      if (column < 0) {
        for (std::size_t k = 0; k < fields.size(); ++k)
          if (fields[k] == "segment") column = static_cast<int>(k);
        return;
      }
      if (!found && column < static_cast<int>(fields.size()) && fields[column] == segment)
        found = line;
    });
    return found;
  };
  Posture posture;
  for (const SegmentData& seg : occupant) {
    const SegmentTrack* t = track.Find(seg.name);
    if (!t) throw Error(file.string(), 0, "the posture has no pose for segment " + seg.name);
    const Eigen::Matrix3d m = t->poses.front().q.toRotationMatrix();
    if (std::abs(m(1, 0)) > 1e-6 || std::abs(m(0, 1)) > 1e-6 || std::abs(m(1, 2)) > 1e-6 ||
        std::abs(m(2, 1)) > 1e-6)
      throw Error(file.string(), line_of(seg.name),
                  seg.name + " has roll or yaw: the planar model takes a pitch (phi2) only");
    posture.pitch[seg.name] = std::atan2(m(0, 2), m(0, 0));
    if (seg.parent.empty())
      posture.root = Eigen::Vector2d(t->poses.front().p.x(), t->poses.front().p.z());
  }
  // Where the chain puts every segment.
  const OccupantModel model(occupant, Environment{}, ModelOptions{});
  std::vector<Eigen::Vector2d> position;
  std::vector<double> angle;
  model.SledFramePlacement(0, PostureCoordinates(posture, occupant), &position, &angle);
  for (std::size_t i = 0; i < occupant.size(); ++i) {
    const Eigen::Vector3d p = track.Find(occupant[i].name)->poses.front().p;
    const Eigen::Vector3d chain(position[i].x(), model.lateral()[i], position[i].y());
    if ((p - chain).norm() > 1e-3) {
      char buffer[256];
      std::snprintf(buffer, sizeof buffer,
                    "%s at (%.3f, %.3f, %.3f) in is %.3f in from where the joints put it from the "
                    "lower torso and the pitches, (%.3f, %.3f, %.3f) in",
                    occupant[i].name.c_str(), p.x() / kInch, p.y() / kInch, p.z() / kInch,
                    (p - chain).norm() / kInch, chain.x() / kInch, chain.y() / kInch,
                    chain.z() / kInch);
      throw Error(file.string(), line_of(occupant[i].name), buffer);
    }
  }
  return posture;
}

// `posture: FILE.csv`, or a map that changes a posture (the file's or the default seated one):
// `root_in: [x, z]` (the lower torso's centre, sled frame) and `pitch_deg: {segment: deg}`.
Posture ReadPostureKey(const ConfigReader& r, const YAML::Node& node, const std::string& config,
                       const std::vector<SegmentData>& occupant) {
  if (node.IsScalar()) return ReadPosture(r, node, config, occupant);
  Posture posture = DefaultSeatedPosture();
  if (node.IsMap() && node["file"]) posture = ReadPosture(r, node["file"], config, occupant);
  std::vector<std::string_view> names;
  for (const SegmentData& seg : occupant) names.push_back(seg.name);
  r.ForEach(node, "posture", {"file", "root_in", "pitch_deg"},
            [&](const std::string& key, const YAML::Node& v) {
              if (key == "root_in") {
                r.Vector<2>(v, "posture root_in", "[x, z] (inches, x forward, z down)");
                posture.root = Eigen::Vector2d(r.Within(v[0], "posture root_in x", -100, 100),
                                               r.Within(v[1], "posture root_in z", -100, 100)) *
                               kInch;
              }
              if (key == "pitch_deg")
                r.ForEach(v, "posture pitch_deg", names,
                          [&](const std::string& segment, const YAML::Node& d) {
                            posture.pitch[segment] =
                                r.Within(d, "pitch_deg " + segment, -360, 360) * kDegToRad;
                          });
            });
  return posture;
}

}  // namespace

SimConfigFile ParseSimConfig(const std::string& text, const std::string& name) {
  const YamlReader r(text, name);
  const YAML::Node& root = r.root();
  SimConfigFile out;
  SimulationConfig& c = out.config;
  c.front = FrontKind::kNone;  // nothing ahead unless the config says so
  std::optional<double> speed, pitch;
  const NamedPulse* row = nullptr;
  bool has_pulse = false;
  std::optional<YAML::Node> top_slack, map_slack, ahead, pitch_node, posture_node;
  r.ForEach(
      root, "the simulation config",
      {"pulse", "initial_speed_ft_s", "pitch_deg", "duration_ms", "step_ms", "output_ms",
       "settle_ms", "restraint", "belt_slack_in", "ahead", "seat", "occupant", "posture"},
      [&](const std::string& key, const YAML::Node& v) {
        if (key == "pulse") {
          has_pulse = true;
          if (v.IsScalar()) {
            std::vector<std::string_view> names;
            for (const NamedPulse& p : NamedPulses()) names.push_back(p.name);
            if (!IsOneOf(v.Scalar(), names)) r.Fail(v, OneOfMessage("pulse", v.Scalar(), names));
            row = FindNamedPulse(v.Scalar());
            out.pulse_name = v.Scalar();
            return;
          }
          r.ForEach(v, "pulse", {"triangle", "trapezoid", "table"},
                    [&](const std::string& kind, const YAML::Node& p) {
                      if (!out.pulse_name.empty()) r.Fail(p, "give one pulse shape");
                      out.pulse_name = kind;
                      if (kind == "table") {
                        c.sled.pulse = TablePulse(r, p, name);
                        return;
                      }
                      std::map<std::string, double> x;
                      const auto keys =
                          kind == "triangle"
                              ? std::vector<std::string_view>{"peak_g", "rise_ms", "duration_ms"}
                              : std::vector<std::string_view>{"peak_g", "rise_ms", "plateau_ms",
                                                              "fall_ms"};
                      r.ForEach(p, kind, keys, [&](const std::string& k, const YAML::Node& n) {
                        if (k == "peak_g") {
                          x[k] = r.Within(n, k, 0.01, 500);
                          return;
                        }
                        // Times up to 10 s (a crash pulse lasts a few hundred ms, a run at
                        // most 2 s): far beyond, a long rise plus a short plateau is the rise
                        // itself in doubles, and the pulse's corners would not increase.
                        const double ms = r.Positive(n, k);
                        if (ms > 10000)
                          r.Fail(n, k + " must be at most 10000 (10 s), got " + n.Scalar());
                        x[k] = ms / 1000;
                      });
                      for (auto k : keys)
                        if (!x.count(std::string(k))) r.Fail(p, kind + " needs " + std::string(k));
                      const double peak = x["peak_g"] * kStandardGravity;
                      if (kind == "triangle") {
                        if (x["duration_ms"] <= x["rise_ms"])
                          r.Fail(p, "triangle duration_ms must exceed rise_ms");
                        c.sled.pulse = Pulse::Triangle(peak, x["rise_ms"], x["duration_ms"]);
                      } else {
                        c.sled.pulse =
                            Pulse::Trapezoid(peak, x["rise_ms"], x["plateau_ms"], x["fall_ms"]);
                      }
                    });
        }
        if (key == "initial_speed_ft_s") speed = r.Within(v, key, 0, 300) * 12 * kInch;
        if (key == "pitch_deg") pitch = r.Within(v, key, -90, 90) * kDegToRad;
        if (key == "duration_ms") c.duration = r.Within(v, key, 1, 2000) / 1000;
        if (key == "step_ms") c.step = r.Within(v, key, 0.001, 1) / 1000;
        if (key == "output_ms") c.output_interval = r.Within(v, key, 0.1, 100) / 1000;
        if (key == "settle_ms") c.settle = r.Within(v, key, 0, 2000) / 1000;
        if (key == "belt_slack_in") {
          c.belt_slack = r.Within(v, key, 0, 12) * kInch;
          top_slack.emplace(v);
        }
        if (key == "restraint") ReadRestraint(r, v, &c, &map_slack);
        if (key == "seat") ReadSeat(r, v, &c);
        if (key == "occupant") OccupantReader(r, &c).Read(v);
        if (key == "posture") posture_node.emplace(v);
        if (key == "ahead") {
          ahead.emplace(v);
          // The default law first: the per-segment laws start from it whatever the order.
          if (v.IsMap() && v["contact"])
            c.front_contact = ReadContact(r, v["contact"], "ahead contact", c.front_contact);
          std::optional<YAML::Node> breakover;
          r.ForEach(
              v, "ahead",
              {"kind", "row_pitch_in", "contact", "head", "chest", "arms", "legs", "breakover"},
              [&](const std::string& k, const YAML::Node& n) {
                if (k == "head") c.front_head = ReadContact(r, n, "ahead head", c.front_contact);
                if (k == "chest") c.front_chest = ReadContact(r, n, "ahead chest", c.front_contact);
                if (k == "arms") c.front_arms = ReadContact(r, n, "ahead arms", c.front_contact);
                if (k == "legs") c.front_legs = ReadContact(r, n, "ahead legs", c.front_contact);
                if (k == "breakover") {
                  ReadBreakover(r, n, "ahead breakover", &c.ahead_breakover);
                  breakover.emplace(n);
                }
                if (k == "kind") {
                  const std::string s = r.OneOf(n, "ahead kind", {"none", "seat", "bulkhead"});
                  c.front = s == "none"   ? FrontKind::kNone
                            : s == "seat" ? FrontKind::kSeatBack
                                          : FrontKind::kBulkhead;
                }
                if (k == "row_pitch_in") {
                  c.row_pitch = r.Within(n, k, 20, 80) * kInch;
                  pitch_node.emplace(n);
                }
              });
          if (breakover && c.front != FrontKind::kSeatBack)
            r.Fail(*breakover, "ahead breakover needs kind seat (a seat back breaks over)");
        }
      });
  if (top_slack && map_slack) {
    const bool top_later = Line(*top_slack) > Line(*map_slack);
    r.Fail(top_later ? *top_slack : *map_slack,
           "the belt slack is given twice (belt_slack_in on line " +
               std::to_string(Line(*top_slack)) + ", restraint slack_in on line " +
               std::to_string(Line(*map_slack)) + "); give one");
  }
  if (!has_pulse) r.Fail(root, "the config needs a pulse (e.g. pulse: far25-562-test2)");
  if (row) {
    c.sled.pulse =
        Pulse::IdealTriangle(row->delta_v_ft_s * 12 * kInch, row->peak_g, row->time_to_peak_s);
    if (!speed) speed = row->delta_v_ft_s * 12 * kInch;
    if (!pitch) pitch = row->seat_pitch_deg * kDegToRad;
  }
  if (!speed) r.Fail(root, "initial_speed_ft_s is required with a triangle or trapezoid pulse");
  if (*speed < c.sled.pulse.DeltaV() - 1e-9)
    r.Fail(root, "initial_speed_ft_s is below the pulse's delta-v (the sled would reverse)");
  c.sled.initial_speed = *speed;
  c.sled.pitch = pitch.value_or(0);
  if (c.output_interval < c.step) r.Fail(root, "output_ms must not be shorter than step_ms");
  if (posture_node) c.posture = ReadPostureKey(r, *posture_node, name, c.occupant);
  // The structure ahead must clear the seated occupant (the knees reach about 25 in forward).
  if (const auto overlaps = OverlapsAhead(c); !overlaps.empty()) {
    std::string list;
    for (const auto& [what, depth] : overlaps) {
      char buffer[96];
      std::snprintf(buffer, sizeof buffer, "%s%s %.2f in", list.empty() ? "" : ", ", what.c_str(),
                    depth / kInch);
      list += buffer;
    }
    char pitch_text[32];
    std::snprintf(pitch_text, sizeof pitch_text, "%g in", c.row_pitch / kInch);
    r.Fail(pitch_node ? *pitch_node : *ahead,
           std::string(c.front == FrontKind::kBulkhead ? "the bulkhead" : "the seat ahead") +
               " at " + pitch_text + " overlaps the seated occupant (" + list +
               " deep): a larger row_pitch_in is needed");
  }
  return out;
}

SimConfigFile ReadSimConfig(const std::filesystem::path& path) {
  return ParseSimConfig(ReadTextFile(path.string()), path.string());
}

}  // namespace crashreel
