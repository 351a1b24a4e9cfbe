#include "tools/crashreel/simulate_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "io/c3d.hpp"
#include "io/channels_csv.hpp"
#include "io/iso_mme.hpp"
#include "io/json.hpp"
#include "io/output_file.hpp"
#include "io/pose_csv.hpp"
#include "io/run_file.hpp"
#include "io/sim_config.hpp"
#include "io/text.hpp"
#include "io/yaml_writer.hpp"
#include "sim/injury/criteria.hpp"
#include "sim/injury/far.hpp"
#include "sim/injury/hic.hpp"
#include "sim/injury/plan.hpp"
#include "sim/kinematics/error.hpp"
#include "tools/crashreel/cli.hpp"

namespace crashreel::cli {
namespace {

std::string Num(double v, const char* format = "%.6g") {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

// A figure to the 6 significant digits it is worth (JSON then holds the shortest text of it).
double Sig(double v) { return std::isfinite(v) ? std::strtod(Num(v).c_str(), nullptr) : v; }

DocValue ContactJson(const dynamics::HeadContact& c) {
  if (!c.happened) return nullptr;
  return DocValue::Object()
      .Set("with", c.with)
      .Set("t", Sig(c.time))
      .Set("speed_ft_s", Sig(c.speed / (12 * kInch)))
      .Set("contact_end", Sig(c.end));
}

// The deepest penetration of the head into the surface it struck (the padding's crush, the
// seed's "panel deflection"): the peak of its <surface>_head_<ellipse>_deflection channels.
double StrikeDeflection(const dynamics::RunResult& r) {
  double peak = 0;
  const std::string prefix = r.head_strike.with + "_head_";
  for (const Channel& c : r.channels)
    if (c.name.rfind(prefix, 0) == 0 && c.name.ends_with("_deflection"))
      for (double v : c.values) peak = std::max(peak, v);
  return peak;
}

// The peak of a channel in `unit` (0 when the run has no such channel).
double PeakOf(const dynamics::RunResult& r, const std::string& name, const char* unit) {
  double p = 0;
  if (const Channel* c = r.Find(name))
    for (double v : c->In(unit)) p = std::max(p, v);
  return p;
}

// Film-analysis targets on the head, in the head's frame (m): one on the face and one on each
// side, where a sled lab sticks its head targets, 0.1 m (front) and 0.08 m (sides) from the
// mass centre (about the GEBOD/Part 572 head's half-length and half-breadth). They are what a
// test's high-speed-video tracking delivers, so a simulation can be compared with it in kind.
struct Target {
  const char* name;
  Eigen::Vector3d local;
};
constexpr double kTargetFront = 0.10, kTargetSide = 0.08;

std::vector<PointTrack> HeadTargets(const crashreel::Run& run) {
  const SegmentTrack* head = run.poses.Find("head");
  if (!head) return {};
  const Target targets[] = {{"HEAD_F", {kTargetFront, 0, 0}},
                            {"HEAD_L", {0, -kTargetSide, 0}},  // SAE J211: y to the right
                            {"HEAD_R", {0, kTargetSide, 0}}};
  const auto time = TimeBase::Of(head->times);
  std::vector<PointTrack> points;
  for (const Target& t : targets) {
    PointTrack p;
    p.name = t.name;
    p.source = "crashreel simulate (head target)";
    p.time = time;
    for (const Pose& pose : head->poses) p.positions.push_back(pose * t.local);
    points.push_back(std::move(p));
  }
  return points;
}

// The occupant's geometry folder under assets/occupants/ and what it is, for the summary.
const char* OccupantAssets(const std::string& occupant) {
  return occupant == "hybrid2-50th" ? "hybrid2-50th" : "50th-male";
}
const char* OccupantText(const std::string& occupant) {
  return occupant == "hybrid2-50th" ? "Part 572 Subpart B Hybrid II 50th-percentile dummy"
                                    : "GEBOD 50th-percentile male human";
}

}  // namespace

std::vector<Flag> SimulateFlags() {
  return {{"--output", true}, {"--quiet", false}, {"--iso-mme", false}, {"--c3d", false}};
}

const std::vector<std::string>& SummaryFigures() {
  static const std::vector<std::string> figures = {"duration_s",
                                                   "hic36.hic",
                                                   "hic36.t1",
                                                   "hic36.t2",
                                                   "si",
                                                   "head_clip3ms_g",
                                                   "chest_clip3ms_g",
                                                   "peaks.head_g",
                                                   "peaks.chest_g",
                                                   "peaks.pelvis_g",
                                                   "peaks.lap_belt_lb",
                                                   "peaks.shoulder_belt_lb",
                                                   "peaks.lumbar_compression_lb",
                                                   "far.pass",
                                                   "far.hic",
                                                   "far.lumbar_compression",
                                                   "far.upper_torso_strap",
                                                   "neck.flexion_lb_ft",
                                                   "neck.extension_lb_ft",
                                                   "neck.flexion_pass",
                                                   "neck.extension_pass",
                                                   "max_head_excursion_in",
                                                   "head_strike.t",
                                                   "head_strike.speed_ft_s",
                                                   "head_strike.contact_end",
                                                   "head_strike.max_deflection_in",
                                                   "head_knee_contact.t",
                                                   "head_knee_contact.speed_ft_s",
                                                   "head_knee_contact.contact_end",
                                                   "energy_residual_of_peak_ke"};
  return figures;
}

DocValue SummaryFigure(const DocValue& summary, const std::string& figure) {
  if (figure.rfind("far.", 0) == 0 && figure != "far.pass") {
    const DocValue* far = summary.Find("far");
    const DocValue* checks = far ? far->Find("checks") : nullptr;
    if (!checks || checks->type() != DocValue::Type::kArray) return nullptr;
    for (const DocValue& c : checks->Items()) {
      const DocValue* measure = c.Find("measure");
      if (!measure || measure->type() != DocValue::Type::kString) continue;
      std::string slug = "far.";
      for (char ch : measure->AsString())
        slug += ch == ' ' || ch == '-' ? '_' : static_cast<char>(std::tolower(ch));
      if (slug == figure && c.Find("value")) return *c.Find("value");
    }
    return nullptr;
  }
  const DocValue* v = &summary;
  std::size_t start = 0;
  while (v && v->type() == DocValue::Type::kObject) {
    const std::size_t dot = figure.find('.', start);
    v = v->Find(figure.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (!v || (v->type() != DocValue::Type::kNumber && v->type() != DocValue::Type::kBool))
    return nullptr;
  return *v;
}

double HeadExcursionTime(const dynamics::RunResult& run) {
  const auto head = static_cast<std::size_t>(
      std::find(run.segment_names.begin(), run.segment_names.end(), "head") -
      run.segment_names.begin());
  double t = run.pose_times.empty() ? 0 : run.pose_times.front(), best = -1e300;
  if (head >= run.segment_names.size()) return t;
  for (std::size_t k = 0; k < run.pose_times.size(); ++k)
    if (run.pose_position[k][head].x() > best) {
      best = run.pose_position[k][head].x();
      t = run.pose_times[k];
    }
  return t;
}

// ISO/TS 13499's dummy type for the fine locations of an occupant's channels: the FAA's Hybrid
// II 50th ("HA", the dummy of FAR 23.562/25.562 sled tests) for hybrid2-50th; none ("00") for the
// GEBOD human, which has no code of its own there.
std::string_view IsoDummyCode(const std::string& occupant) {
  return occupant == "hybrid2-50th" ? "HA" : "00";
}

crashreel::Run IsoMmeChannels(const crashreel::Run& run, const std::string& occupant) {
  crashreel::Run coded;
  coded.title = run.title;
  coded.source = run.source;
  for (const Channel& c : run.channels)
    if (const auto code = IsoCodeOf(c.name, '1', '1', IsoDummyCode(occupant), '0')) {
      coded.channels.push_back(c);
      coded.channels.back().code = *code;
    }
  return coded;
}

// The belts of the run's scene.yaml: each strap from its anchor (the simulation's, in the
// sled's x-z plane, set out to the side) over the surface of the segment it pulls (its contact
// ellipsoid, 6 % out so that the webbing shows over the drawn segment), inches. The simulation's
// strap is planar: its line of action runs from the anchor to one point of the segment; the
// drawing wraps it round the body as the webbing lies.
DocValue SceneBelts(const dynamics::SimulationConfig& config, const crashreel::Run& run) {
  const dynamics::Environment env = dynamics::BuildEnvironment(config, config.occupant);
  DocValue belts = DocValue::Array();
  auto in = [](const Eigen::Vector3d& v) {
    return DocValue::Array({Sig(v.x() / kInch), Sig(v.y() / kInch), Sig(v.z() / kInch)});
  };
  auto on = [&](const std::string& segment, const Eigen::Vector3d& p) {
    return DocValue::Object().Set("segment", segment).Set("point", in(p));
  };
  // An anchor on the sled, or on the stroking bucket that carries it (the run's track of that
  // structure body, whose frame is the sled frame at rest).
  auto anchor = [&](const dynamics::Belt& b, const Eigen::Vector3d& p) {
    if (b.body >= 0) return on(env.bodies.at(static_cast<std::size_t>(b.body)).name, p);
    return DocValue::Object().Set("sled", in(p));
  };
  // A point of ellipsoid `e` in its own axes (unit-sphere direction d), in the segment frame.
  auto surface = [](const dynamics::ContactEllipse& e, const Eigen::Vector3d& d) {
    const Eigen::Vector3d local(e.a * d.x(), e.b * d.y(), e.c * d.z());
    return Eigen::Vector3d(e.centre +
                           Eigen::AngleAxisd(e.pitch, Eigen::Vector3d::UnitY()) * (1.06 * local));
  };
  Eigen::Vector3d buckle = Eigen::Vector3d::Zero();  // lower torso, where the shoulder belt ends
  for (const dynamics::Belt& b : env.belts) {
    const dynamics::SegmentData& seg = config.occupant.at(static_cast<std::size_t>(b.segment));
    const dynamics::ContactEllipse& e = seg.ellipses.at(0);
    DocValue path = DocValue::Array();
    if (b.name == "lap_belt") {
      // Across the lap where the thighs meet the pelvis: from the anchors up the sides of the
      // thighs, over their tops at the hip joints and between them (the buckle). The hips and
      // the thighs' cross-section come from the right thigh (the left mirrors it).
      const auto thigh = std::find_if(config.occupant.begin(), config.occupant.end(),
                                      [](const auto& d) { return d.name == "right_thigh"; });
      if (thigh == config.occupant.end() || thigh->ellipses.empty()) continue;
      const Eigen::Vector3d hip = thigh->joint_in_parent;
      const double lateral = thigh->ellipses[0].b, vertical = thigh->ellipses[0].a;
      // The thigh's axis lies to the side of the hip joint by the joint's offset in the thigh.
      const double x = hip.x() + 2.0 * kInch, y = std::abs(hip.y() - thigh->joint_in_child.y());
      const double out = y + 1.08 * lateral, top = hip.z() - 1.15 * vertical;
      // Between the thighs the webbing crosses the pelvis: over its contact ellipsoid there.
      const double ex = std::clamp((x - e.centre.x()) / (1.06 * e.a), -0.95, 0.95);
      const double pelvis_top = surface(e, Eigen::Vector3d(ex, 0, -std::sqrt(1 - ex * ex))).z();
      const Eigen::Vector3d side(x, out, hip.z()),
          upper(x, y + 0.75 * lateral, top + 0.3 * vertical), over(x, y, top),
          inner(x, y - 0.75 * lateral, top + 0.3 * vertical),
          middle(x, 0, std::min(top, pelvis_top));
      auto mirror = [](Eigen::Vector3d v) {
        v.y() = -v.y();
        return v;
      };
      path.Add(anchor(b, Eigen::Vector3d(b.anchor.x(), out + 1.0 * kInch, b.anchor.y())));
      for (const Eigen::Vector3d& p :
           {side, upper, over, middle, mirror(over), mirror(upper), mirror(side)})
        path.Add(on(seg.name, p));
      path.Add(anchor(b, Eigen::Vector3d(b.anchor.x(), -(out + 1.0 * kInch), b.anchor.y())));
      buckle = middle;
    } else {
      // Over the left shoulder, down across the chest to the lap belt's buckle.
      path.Add(anchor(b, Eigen::Vector3d(b.anchor.x(), -0.55 * e.b, b.anchor.y())));
      const Eigen::Vector3d top(-0.25, -0.45, -0.86), front(0.8, 0.4, 0.45);
      for (int k = 0; k <= 6; ++k) {
        const double s = k / 6.0;
        path.Add(on(seg.name, surface(e, ((1 - s) * top + s * front).normalized())));
      }
      if (config.occupant.size() > 0 && buckle != Eigen::Vector3d::Zero())
        path.Add(on(config.occupant[0].name, buckle));
    }
    // The simulation's channel of this strap's tension (the shoulder belt's is torso_strap).
    const std::string channel = b.name == "lap_belt" ? "lap_belt" : "torso_strap";
    DocValue belt = DocValue::Object()
                        .Set("name", b.name)
                        .Set("path", path)
                        .Set("width", 2)
                        .Set("color", "#2f4f7f");
    if (run.FindChannel(channel)) belt.Set("tension", channel);
    belts.Add(belt);
  }
  return belts;
}

// The forces the run's scene.yaml draws as arrows: the occupant's contacts with the structure
// ahead that touched (at the points the law used) and the belts' tensions at their anchors;
// the scale a 1, 2, 5 x 10^k number of lbf per inch that draws the largest of them 6-15 in long.
void SceneForces(const dynamics::SimulationConfig& config, const crashreel::Run& run,
                 DocValue* scene) {
  const dynamics::Environment env = dynamics::BuildEnvironment(config, config.occupant);
  DocValue forces = DocValue::Array();
  double peak = 0;
  auto peak_of = [&](const std::string& channel) {
    if (const Channel* c = run.FindChannel(channel))
      for (double v : c->values)
        if (std::isfinite(v)) peak = std::max(peak, v);
  };
  for (const dynamics::PlaneContact& pc : env.contacts) {
    const std::string& surface = env.surfaces[static_cast<std::size_t>(pc.surface)].name;
    if (!dynamics::IsStructureAhead(surface)) continue;
    const dynamics::SegmentData& seg = config.occupant.at(static_cast<std::size_t>(pc.segment));
    const std::string base =
        surface + "_" + seg.name + "_" + seg.ellipses.at(static_cast<std::size_t>(pc.ellipse)).name;
    if (!run.FindChannel(base + "_px")) continue;  // it never touched
    bool listed = false;
    for (const DocValue& f : forces.Items())
      if (const DocValue* c = f.Find("contact"); c && c->AsString() == base) listed = true;
    if (listed) continue;
    DocValue force = DocValue::Object().Set("contact", base);
    const SegmentTrack* track = run.poses.Find(seg.name);
    if (track && !track->poses.empty() && std::abs(track->poses[0].p.y()) > 1e-9)
      force.Set("y", Sig(track->poses[0].p.y() / kInch));
    forces.Add(force);
    peak_of(base + "_force");
  }
  for (const dynamics::Belt& b : env.belts) {
    const std::string channel = b.name == "lap_belt" ? "lap_belt" : "torso_strap";
    if (!run.FindChannel(channel)) continue;
    forces.Add(DocValue::Object().Set("belt", b.name));
    peak_of(channel);
  }
  if (forces.Items().empty() || !(peak > 0)) return;
  const double peak_lb = peak / kPoundForce;
  double scale = 1;  // lbf per in
  for (int decade = 0; decade <= 6 && peak_lb / scale > 15; ++decade)
    for (double m : {1.0, 2.0, 5.0})
      if (peak_lb / scale > 15) scale = m * std::pow(10.0, decade);
  char text[64];
  std::snprintf(text, sizeof text, "%g lbf per in", scale);
  scene->Set("force_scale", std::string(text)).Set("forces", forces);
}

dynamics::RunResult WriteRun(const dynamics::SimulationConfig& config, const std::string& title,
                             const std::string& source, const std::filesystem::path& dir,
                             const std::filesystem::path& assets, bool progress,
                             RunSummary* summary, bool iso_mme, bool c3d) {
  int last_percent = -1;
  const auto report = [&](double f) {
    // An interrupt stops the run here; nothing has been written yet.
    if (g_interrupted) throw Interrupted(source);
    const int percent = static_cast<int>(f * 100);
    if (!progress || percent / 10 == last_percent / 10) return;
    last_percent = percent;
    std::fprintf(stderr, "\rsimulating %3d %%", percent);
    if (percent >= 100) std::fprintf(stderr, "\n");
  };
  const dynamics::RunResult r = dynamics::Simulate(config, report);
  if (progress && last_percent < 100) std::fprintf(stderr, "\rsimulating 100 %%\n");
  const std::string step = "step_ms " + Num(config.step * 1000, "%g");
  if (r.diverged_at >= 0)
    throw Error(source, 0,
                "the simulation is numerically unstable: the state stopped being finite at t = " +
                    Num(r.diverged_at, "%.4f") + " s (" + step +
                    " is too coarse for the stiffest contact, belt or joint stop; a smaller "
                    "step_ms or softer laws fix it)");
  if (r.energy_error > kEnergyRefused)
    throw Error(source, 0,
                "the simulation is numerically unstable: its energy balance is off by " +
                    Num(r.energy_error * 100, "%.1f") + " % of the peak kinetic energy (" + step +
                    "; verified runs close within 1 %): a smaller step_ms or softer laws fix it");
  RunSummary s;
  if (r.energy_error > kEnergyWarned)
    s.warnings.push_back("the energy balance closes only to " + Num(r.energy_error * 100, "%.1f") +
                         " % of the peak kinetic energy (verified runs: within 1 %); " + step +
                         " may be too coarse: results are approximate");

  // Every file is written under a temporary name and they all appear together at the end.
  OutputSet files(dir);
  // The run folder is the Run's serialisation (io/run_file.hpp): poses (sled frame) and the
  // sled's track in inches and Bryant degrees, channels in g, lb and in, events.
  const crashreel::Run run = dynamics::ToRun(r, title);
  AddRunFiles(run, &files);

  // Criteria of the unfiltered model signals (the model has no sensor noise; `crashreel
  // criteria RUN/channels.csv` applies the SAE J211 filters).
  const std::vector<double>& t = r.channel_time->times;
  const std::vector<double> head = r.Find("head_ar")->In("g");
  const std::vector<double> chest = r.Find("chest_ar")->In("g");
  const injury::HicResult hic = injury::Hic(t, head);
  s.hic = hic.hic;
  s.hic_t1 = hic.t1;
  s.hic_t2 = hic.t2;
  s.si = injury::SeverityIndex(t, head);
  s.head_clip3ms_g = injury::ClipCumulative(t, head);
  s.chest_clip3ms_g = injury::ClipCumulative(t, chest);
  s.head_peak_g = PeakOf(r, "head_ar", "g");
  s.chest_peak_g = PeakOf(r, "chest_ar", "g");
  s.pelvis_peak_g = PeakOf(r, "pelvis_ar", "g");
  s.lap_belt_peak_lb = PeakOf(r, "lap_belt", "lb");
  s.shoulder_belt_peak_lb = PeakOf(r, "torso_strap", "lb");
  s.lumbar_compression_lb = PeakOf(r, "lumbar_compression", "lb");
  injury::FarMeasures far;
  // FAR 25.562(c)(5): HIC over the head's contact with the seat or structure ahead; with no
  // such contact the HIC requirement does not apply (a head meeting its own knees is not a
  // strike on structure: it is reported, with HIC36 above, but not checked).
  if (r.head_strike.happened) {
    // A strike in the record's last samples: the interval stops at the record's end.
    const double t1 = std::min(std::max(r.head_strike.end, r.head_strike.time + 2e-4), t.back());
    const double t0 = std::min(r.head_strike.time, t1 - 2e-4);
    far.hic = injury::Hic(t, head, injury::HicOptions{injury::kUnlimitedWindow, t0, t1}).hic;
  }
  // The upper neck's moment peaks against the seed report's tolerances (not FAR limits).
  DocValue neck(nullptr);
  if (const Channel* my = r.Find("neck_upper_my")) {
    for (double v : my->In("ftlb")) {
      s.neck_flexion_lb_ft = std::max(s.neck_flexion_lb_ft, v);
      s.neck_extension_lb_ft = std::max(s.neck_extension_lb_ft, -v);
    }
    const bool flexion = s.neck_flexion_lb_ft <= injury::kNeckFlexionToleranceLbFt;
    const bool extension = s.neck_extension_lb_ft <= injury::kNeckExtensionToleranceLbFt;
    s.neck_text = "  neck flexion " + Num(s.neck_flexion_lb_ft, "%.1f") + " lb·ft" +
                  (flexion ? " <= " : " > ") + Num(injury::kNeckFlexionToleranceLbFt, "%g") +
                  (flexion ? "  pass" : "  FAIL") + ", extension " +
                  Num(s.neck_extension_lb_ft, "%.1f") + " lb·ft" + (extension ? " <= " : " > ") +
                  Num(injury::kNeckExtensionToleranceLbFt, "%g") +
                  (extension ? "  pass" : "  FAIL") + " (the seed report's tolerances)\n";
    neck = DocValue::Object()
               .Set("flexion_lb_ft", Sig(s.neck_flexion_lb_ft))
               .Set("extension_lb_ft", Sig(s.neck_extension_lb_ft))
               .Set("flexion_pass", flexion)
               .Set("extension_pass", extension);
  }
  far.lumbar_compression_lb = s.lumbar_compression_lb;
  if (r.Find("torso_strap")) far.strap_tension_lb.push_back(s.shoulder_belt_peak_lb);
  DocValue checks = DocValue::Array();
  for (const injury::FarCheck& c : injury::FarChecks(far)) {
    s.far_pass = s.far_pass && c.pass;
    s.far_text += "  " + c.measure + " " + Num(c.value, "%.1f") + (c.unit.empty() ? "" : " ") +
                  c.unit + (c.pass ? " <= " : " > ") + Num(c.limit, "%g") +
                  (c.pass ? "  pass\n" : "  FAIL\n");
    checks.Add(DocValue::Object()
                   .Set("measure", c.measure)
                   .Set("value", Sig(c.value))
                   .Set("limit", Sig(c.limit))
                   .Set("pass", c.pass));
  }
  DocValue warnings = DocValue::Array();
  for (const std::string& w : s.warnings) warnings.Add(w);
  const DocValue json =
      DocValue::Object()
          .Set("title", title)
          .Set("occupant", r.occupant)
          .Set("duration_s", Sig(config.duration))
          .Set("filter", "none (model signals)")
          .Set("hic36", DocValue::Object()
                            .Set("hic", Sig(s.hic))
                            .Set("t1", Sig(s.hic_t1))
                            .Set("t2", Sig(s.hic_t2)))
          .Set("si", Sig(s.si))
          .Set("head_clip3ms_g", Sig(s.head_clip3ms_g))
          .Set("chest_clip3ms_g", Sig(s.chest_clip3ms_g))
          .Set("peaks", DocValue::Object()
                            .Set("head_g", Sig(s.head_peak_g))
                            .Set("chest_g", Sig(s.chest_peak_g))
                            .Set("pelvis_g", Sig(s.pelvis_peak_g))
                            .Set("lap_belt_lb", Sig(s.lap_belt_peak_lb))
                            .Set("shoulder_belt_lb", Sig(s.shoulder_belt_peak_lb))
                            .Set("lumbar_compression_lb", Sig(s.lumbar_compression_lb)))
          .Set("far", DocValue::Object().Set("pass", s.far_pass).Set("checks", checks))
          .Set("neck", neck)
          .Set("max_head_excursion_in", Sig(r.head_excursion / kInch))
          .Set("head_strike", r.head_strike.happened
                                  ? ContactJson(r.head_strike)
                                        .Set("max_deflection_in", Sig(StrikeDeflection(r) / kInch))
                                  : DocValue(nullptr))
          .Set("head_knee_contact", ContactJson(r.head_knee))
          .Set("energy_residual_of_peak_ke", Sig(r.energy_error))
          .Set("warnings", warnings);
  s.json = WriteJson(json);
  files.Add("summary.json", s.json);

  // scene.yaml: the default assets by absolute path.
  const std::filesystem::path a = std::filesystem::absolute(assets);
  auto object = [&](const char* name, const std::filesystem::path& geometry, const char* color) {
    return DocValue::Object()
        .Set("name", name)
        .Set("geometry", geometry.string())
        .Set("attach", "sled")
        .Set("color", color)
        .Set("units", "in");
  };
  DocValue objects = DocValue::Array();
  // A seat that moves (an energy-absorbing seat's stroking pan, a back breaking over) is drawn
  // in its parts, each riding its structure body's pose (which moves it from where it stands
  // at rest); a rigid seat is the one mesh.
  const auto& bodies = r.structure_names;
  const auto has = [&](const char* name) {
    return std::find(bodies.begin(), bodies.end(), name) != bodies.end();
  };
  const bool ahead_moves = has("seat_ahead_back");
  if (has("seat_pan") || has("seat_back") || ahead_moves) {
    auto part = [&](const char* name, const char* file, const char* segment, bool row) {
      DocValue o =
          DocValue::Object().Set("name", name).Set("geometry", (a / "seats" / file).string());
      if (segment)
        o.Set("segment", segment);
      else
        o.Set("attach", "sled");
      o.Set("color", "#6f7684").Set("units", "in").Set("row", row);
      return o;
    };
    const char* pan = has("seat_pan") ? "seat_pan" : nullptr;
    objects.Add(part("seat-frame", "seat-frame.obj", nullptr, true));
    objects.Add(part("seat-pan", "seat-pan.obj", pan, true));
    // The row ahead (seat2) copies the frame and the pan at rest; a back ahead that breaks over
    // is drawn on its own body, one row pitch ahead.
    objects.Add(
        part("seat-back", "seat-back.obj", has("seat_back") ? "seat_back" : pan, !ahead_moves));
    if (ahead_moves)
      objects.Add(part("seat-back-ahead", "seat-back.obj", "seat_ahead_back", false)
                      .Set("position", DocValue::Array({Sig(config.row_pitch / kInch), 0, 0})));
  } else {
    objects.Add(object("seat", a / "seats" / "seat.obj", "#6f7684"));
  }
  objects.Add(object("floor", a / "seats" / "floor.obj", "#c3c7cf"));
  if (config.front == dynamics::FrontKind::kBulkhead)
    objects.Add(object("bulkhead", a / "seats" / "bulkhead.obj", "#9aa1ad")
                    .Set("position", DocValue::Array({Sig(config.row_pitch / kInch), 0, 0})));
  DocValue scene =
      DocValue::Object()
          .Set("poses", "poses.csv")
          .Set("sled", "sled.csv")
          .Set("occupant",
               (a / "occupants" / OccupantAssets(r.occupant) / "occupant.yaml").string())
          .Set("units", "in")
          .Set("objects", objects);
  if (config.front == dynamics::FrontKind::kSeatBack)
    scene.Set("seat2", DocValue::Object().Set("row_pitch", Sig(config.row_pitch / kInch)));
  scene
      .Set("view",
           DocValue::Object().Set("mode", "shaded").Set("ref", "sled").Set("background", "#ffffff"))
      .Set("camera", DocValue::Object().Set("preset", "side").Set("projection", "ortho"))
      .Set("output", DocValue::Object()
                         .Set("size", DocValue::Array({1280, 720}))
                         .Set("fps", 30)
                         .Set("slowdown", 20))
      .Set("overlay", DocValue::Object().Set("time", true))
      // The head's path (its face target, where FAR 25.562 head excursion is read), in red.
      .Set("traces",
           DocValue::Array({DocValue::Object()
                                .Set("segment", "head")
                                .Set("point", DocValue::Array({Sig(kTargetFront / kInch), 0, 0}))
                                .Set("color", "#d0201c")
                                .Set("width", 2)}));
  if (DocValue belts = SceneBelts(config, run); !belts.Items().empty()) scene.Set("belts", belts);
  SceneForces(config, run, &scene);
  // A panel of the head acceleration (HIC window shaded), the lumbar load and the lap belt
  // beside the view, a cursor at each frame's time.
  // A stroking seat: its stroke and the lumbar column's axial deformation instead of the belt.
  DocValue plots = DocValue::Array({"head_ar", "lumbar_compression"});
  if (run.FindChannel("seat_stroke") && run.FindChannel("lumbar_deformation"))
    plots = DocValue::Array({"head_ar", "lumbar_compression", "lumbar_deformation", "seat_stroke"});
  else if (run.FindChannel("lap_belt"))
    plots = DocValue::Array({"head_ar", "lumbar_compression", "lap_belt"});
  scene.Set("panel", DocValue::Object().Set("side", "right").Set("size", 0.36).Set("plots", plots));
  files.Add("scene.yaml", WriteYaml(scene, title + ": written by crashreel simulate"));
  if (c3d) {
    // The head's film targets as a motion-capture lab's C3D (millimetres, Intel floats).
    files.Add("targets.c3d", FormatC3d(HeadTargets(run), {}));
    s.c3d = dir / "targets.c3d";
  }
  if (g_interrupted) throw Interrupted(source);
  if (iso_mme) {
    // A folder written whole under a temporary name and renamed (io/iso_mme.hpp), before the
    // run files appear: a failure leaves neither.
    IsoMmeHeader h;
    h.title = title;
    h.test_type = "sled test, simulated (crashreel planar occupant model)";
    const std::string_view dummy = IsoDummyCode(config.occupant_name);
    h.comments = {"written by crashreel simulate from " + source,
                  "model signals, unfiltered; occupant " + config.occupant_name +
                      (dummy == "HA" ? " coded as FAA Hybrid II 50th (HA)"
                                     : " (a human model: no dummy type, fine locations 00)") +
                      " at test object 1, seat position 1; SAE J211 axes"};
    s.iso_mme = WriteIsoMme(IsoMmeChannels(run, config.occupant_name), dir / "iso-mme", h);
  }
  try {
    files.Commit();
  } catch (const Error&) {
    std::error_code ec;
    if (iso_mme) std::filesystem::remove_all(dir / "iso-mme", ec);
    throw;
  }
  if (summary) *summary = s;
  return r;
}

int SimulateCommand(const Arguments& a, std::ostream& out, std::ostream& err,
                    const std::filesystem::path& assets) {
  if (a.positional.size() != 1) throw UsageError("simulate needs one CONFIG.yaml");
  const auto* output = a.Value("--output");
  if (!output) throw UsageError("simulate needs -o RUN_DIR");
  const SimConfigFile file = ReadSimConfig(a.positional[0]);
  const std::filesystem::path dir = *output;
  std::error_code ec;
  const bool existed = std::filesystem::exists(dir, ec);
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir.string(), 0, "cannot create the run folder: " + ec.message());
  RunSummary s;
  const bool progress = !a.Has("--quiet") && ::isatty(2) != 0;
  dynamics::RunResult r;
  try {
    r = WriteRun(file.config, std::filesystem::path(a.positional[0]).stem().string(),
                 a.positional[0], dir, assets, progress, &s, a.Has("--iso-mme"), a.Has("--c3d"));
  } catch (const Error&) {
    // Nothing was renamed into place: the folder we made holds no file of the run.
    if (!existed) std::filesystem::remove_all(dir, ec);
    throw;
  }
  for (const std::string& w : s.warnings) err << "warning: " << w << "\n";
  out << "crashreel simulate: " << a.positional[0] << " -> " << dir.string() << "\n";
  out << "  occupant " << r.occupant << " (" << OccupantText(r.occupant) << ")\n";
  if (!s.iso_mme.empty()) out << "  ISO-MME: " << s.iso_mme.string() << "\n";
  if (!s.c3d.empty()) out << "  C3D head targets: " << s.c3d.string() << "\n";
  out << "  HIC36 " << Num(s.hic, "%.0f") << " (" << Num(s.hic_t1 * 1000, "%.1f") << "-"
      << Num(s.hic_t2 * 1000, "%.1f") << " ms), SI " << Num(s.si, "%.0f") << ", head 3 ms clip "
      << Num(s.head_clip3ms_g, "%.1f") << " g, peak head " << Num(s.head_peak_g, "%.1f") << " g\n";
  out << "  lap belt " << Num(s.lap_belt_peak_lb, "%.0f") << " lb, lumbar compression "
      << Num(s.lumbar_compression_lb, "%.0f") << " lb, max head excursion "
      << Num(r.head_excursion / kInch, "%.1f") << " in\n";
  if (r.head_strike.happened)
    out << "  head strike on the " << (r.head_strike.with == "bulkhead" ? "bulkhead" : "seat ahead")
        << " at " << Num(r.head_strike.time * 1000, "%.1f") << " ms, "
        << Num(r.head_strike.speed / (12 * kInch), "%.1f") << " ft/s\n";
  if (r.head_knee.happened)
    out << "  head meets the knees at " << Num(r.head_knee.time * 1000, "%.1f") << " ms, "
        << Num(r.head_knee.speed / (12 * kInch), "%.1f") << " ft/s\n";
  if (!r.head_strike.happened) out << "  no head strike on structure: HIC not checked\n";
  out << "  FAR " << (s.far_pass ? "pass" : "FAIL") << "\n" << s.far_text << s.neck_text;
  out << "  energy residual " << Num(r.energy_error * 100, "%.2f") << " % of peak KE\n";
  return 0;
}

}  // namespace crashreel::cli
