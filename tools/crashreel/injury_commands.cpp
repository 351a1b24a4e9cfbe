#include "tools/crashreel/injury_commands.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>
#include <ostream>
#include <string>

#include "io/channels_csv.hpp"
#include "io/iso_mme.hpp"
#include "io/json.hpp"
#include "io/padding_csv.hpp"
#include "io/text.hpp"
#include "sim/injury/cfc.hpp"
#include "sim/injury/criteria.hpp"
#include "sim/injury/far.hpp"
#include "sim/injury/hic.hpp"
#include "sim/injury/padding.hpp"
#include "sim/injury/plan.hpp"
#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel::cli {
namespace {

using namespace crashreel::injury;

std::string Num(double v, const char* format = "%.10g") {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

std::string OneFile(const Arguments& a, const std::string& command, const char* what) {
  if (a.positional.empty())
    throw UsageError("'" + command + "' needs a channel file: crashreel " + command + " " + what);
  if (a.positional.size() > 1) throw UsageError("unexpected argument '" + a.positional[1] + "'");
  return a.positional[0];
}

// --window 15|36|none or a positive number of milliseconds.
double ParseWindow(const std::string& text) {
  if (text == "none") return kUnlimitedWindow;
  const auto v = ParseDouble(text);
  if (!v || !std::isfinite(*v) || *v <= 0)
    throw UsageError("--window needs 15, 36, none or a number of milliseconds, got '" + text + "'");
  return *v * 1e-3;
}

std::string WindowName(double window) {
  if (std::isinf(window)) return "HIC";
  if (window == kHic15Window) return "HIC15";
  if (window == kHic36Window) return "HIC36";
  return "HIC(" + Num(window * 1e3, "%g") + " ms)";
}

DocValue WindowJson(double window) {
  if (std::isinf(window)) return nullptr;
  return window * 1e3;
}

int ParseCfc(const std::string& text) {
  for (int c : kCfcClasses)
    if (text == std::to_string(c)) return c;
  throw UsageError("--cfc must be one of 60, 180, 600, 1000, got '" + text + "'");
}

// By name ("head_ax"), column ("head_ax_g") or ISO/TS 13499 code.
const Channel* FindChannel(const Run& run, const std::string& name) {
  for (const Channel& c : run.channels)
    if (c.name == name || c.name + "_" + c.unit_of_origin == name ||
        (!c.code.empty() && c.code == name))
      return &c;
  return nullptr;
}

const Channel& NeedChannel(const Run& run, const std::string& flag, const std::string& name) {
  if (const Channel* c = FindChannel(run, name)) return *c;
  std::vector<std::string> names;
  for (const Channel& c : run.channels) names.push_back(c.name);
  const std::vector<std::string_view> views(names.begin(), names.end());
  throw UsageError(run.source + ": no channel '" + name + "'; " + OneOfMessage(flag, name, views));
}

void RequireAcceleration(const Channel& c, const char* what) {
  if (c.quantity != Quantity::kAcceleration)
    throw UsageError("channel '" + ChannelLabel(c) + "' is not an acceleration; " + what +
                     " needs one (unit g, mps2 or ftps2)");
}

struct Interval {
  std::optional<double> from, to;
};

Interval ParseInterval(const Arguments& a) {
  Interval i;
  if (const auto* v = a.Value("--from")) i.from = ParseSeconds("--from", *v);
  if (const auto* v = a.Value("--to")) i.to = ParseSeconds("--to", *v);
  if (i.from && i.to && !(*i.to > *i.from)) throw UsageError("--to must be after --from");
  return i;
}

char OneChar(const std::string& flag, const std::string& v) {
  if (v.size() != 1 || !std::isalnum(static_cast<unsigned char>(v[0])))
    throw UsageError(flag + " needs one character of the ISO/TS 13499 code (e.g. 1), got '" + v +
                     "'");
  return static_cast<char>(std::toupper(static_cast<unsigned char>(v[0])));
}

}  // namespace

crashreel::Run LoadChannelRun(const Arguments& a, const std::string& file, std::ostream& err) {
  IsoMmeOptions options;
  if (const auto* v = a.Value("--object")) options.object = OneChar("--object", *v);
  if (const auto* v = a.Value("--seat")) options.position = OneChar("--seat", *v);
  crashreel::Run run;
  if (LooksLikeIsoMme(file)) {
    run = ReadIsoMme(file, options);
  } else {
    if (options.object || options.position)
      throw UsageError("--object and --seat choose the occupant of an ISO-MME test; " + file +
                       " is a channel file");
    ChannelTable table = ReadChannelsCsv(file);
    run.source = table.file;
    run.channels = std::move(table.channels);
  }
  for (const std::string& w : run.warnings) err << "warning: " << w << "\n";
  return run;
}

std::vector<Flag> HicFlags() {
  return {{"--column", true}, {"--columns", true}, {"--window", true},   {"--from", true},
          {"--to", true},     {"--cfc", true},     {"--iso6487", false}, {"--json", false},
          {"--seat", true},   {"--object", true}};
}

int HicCommand(const Arguments& a, std::ostream& out, std::ostream& err) {
  const crashreel::Run run =
      LoadChannelRun(a, OneFile(a, "hic", "FILE.csv|TEST.mme [--column C]"), err);
  std::vector<const Channel*> parts;
  if (a.Value("--column") && a.Value("--columns"))
    throw UsageError("give --column or --columns, not both");
  if (const auto* v = a.Value("--column")) {
    parts.push_back(&NeedChannel(run, "--column", *v));
  } else if (const auto* cols = a.Value("--columns")) {
    for (const auto name : Split(*cols, ','))
      parts.push_back(&NeedChannel(run, "--columns", std::string(Trim(name))));
    if (parts.size() < 2 || parts.size() > 3)
      throw UsageError("--columns needs two or three channels, e.g. head_ax,head_ay,head_az");
  } else {
    parts = AccelerationComponents(run, "head");
    if (parts.empty()) {
      for (const Channel& c : run.channels)
        if (c.quantity == Quantity::kAcceleration) parts.push_back(&c);
      if (parts.size() != 1)
        throw UsageError(run.source +
                         ": no head_ax/head_ay/head_az channels; name the channel with --column "
                         "C or --columns X,Y,Z");
    }
  }
  for (const Channel* c : parts) RequireAcceleration(*c, "HIC");
  const Interval interval = ParseInterval(a);
  HicOptions o;
  o.from = interval.from;
  o.to = interval.to;
  // FAR HIC is over the head-contact period without a window limit: with an interval and no
  // --window, the window is unlimited.
  o.window = (interval.from || interval.to) ? kUnlimitedWindow : kHic36Window;
  if (const auto* v = a.Value("--window")) o.window = ParseWindow(*v);
  const int cfc = a.Value("--cfc") ? ParseCfc(*a.Value("--cfc")) : 0;
  const CfcConstant constant = a.Has("--iso6487") ? CfcConstant::kIso6487 : CfcConstant::kSaeJ211;
  if (a.Has("--iso6487") && !cfc) throw UsageError("--iso6487 needs --cfc");
  const std::vector<double> signal = Combine(parts, cfc, constant);
  const std::span<const double> t = parts[0]->times();
  HicResult r;
  try {
    r = Hic(t, signal, o);
  } catch (const Error& e) {
    throw UsageError(run.source + ": " + e.what());
  }
  if (a.Has("--json")) {
    out << WriteJson(DocValue::Object()
                         .Set("hic", r.hic)
                         .Set("t1", r.found ? DocValue(r.t1) : DocValue())
                         .Set("t2", r.found ? DocValue(r.t2) : DocValue())
                         .Set("window_ms", WindowJson(o.window)),
                     -1);
    return 0;
  }
  out << run.source << ": " << (parts.size() > 1 ? "resultant of " : "") << ChannelLabels(parts)
      << (cfc ? ", CFC " + std::to_string(cfc) + SourceFilterNote(parts, cfc)
              : std::string(", unfiltered"));
  if (o.from || o.to)
    out << ", within " << Num(o.from.value_or(t.front()), "%.6g") << " .. "
        << Num(o.to.value_or(t.back()), "%.6g") << " s";
  out << "\n";
  if (!r.found) {
    out << WindowName(o.window) << " 0 (no window with a positive mean)\n";
    return 0;
  }
  out << WindowName(o.window) << " " << Num(r.hic, "%.2f") << "  t1 " << Num(r.t1, "%.5f")
      << " s  t2 " << Num(r.t2, "%.5f") << " s  (" << Num((r.t2 - r.t1) * 1e3, "%.2f") << " ms)\n";
  return 0;
}

// ---------------------------------------------------------------------------------------------

std::vector<Flag> CriteriaFlags() {
  return {{"--from", true},  {"--to", true},   {"--no-filter", false},
          {"--json", false}, {"--seat", true}, {"--object", true}};
}

namespace {

// One line of text output and one JSON member per computed value.
class Report {
 public:
  void Section(const std::string& title, const std::string& key) {
    text_ += title + "\n";
    json_.Set(key, DocValue::Object());
    section_ = key;
  }
  void Member(const std::string& key, DocValue value) {
    DocValue section = *json_.Find(section_);
    section.Set(key, std::move(value));
    json_.Set(section_, std::move(section));
  }
  void Line(const std::string& label, const std::string& value) {
    char buffer[256];
    std::snprintf(buffer, sizeof buffer, "  %-24s %s\n", label.c_str(), value.c_str());
    text_ += buffer;
  }
  void Raw(const std::string& key, DocValue value) { json_.Set(key, std::move(value)); }
  void Text(const std::string& s) { text_ += s; }
  std::string Json() const { return WriteJson(json_, -1); }
  const std::string& TextOut() const { return text_; }

 private:
  std::string text_;
  DocValue json_ = DocValue::Object();
  std::string section_;
};

DocValue HicJson(const HicResult& r) {
  return DocValue::Object()
      .Set("hic", r.hic)
      .Set("t1", r.found ? DocValue(r.t1) : DocValue())
      .Set("t2", r.found ? DocValue(r.t2) : DocValue());
}

std::string HicText(const HicResult& r) {
  if (!r.found) return "0 (no window with a positive mean)";
  return Num(r.hic, "%.2f") + "  on " + Num(r.t1, "%.5f") + " .. " + Num(r.t2, "%.5f") + " s";
}

std::string Lb(double newtons) { return Num(newtons / kPoundForce, "%.1f") + " lb"; }

}  // namespace

int CriteriaCommand(const Arguments& a, std::ostream& out, std::ostream& err) {
  const crashreel::Run run =
      LoadChannelRun(a, OneFile(a, "criteria", "CHANNELS.csv|TEST.mme"), err);
  const bool filter = !a.Has("--no-filter");
  const Interval interval = ParseInterval(a);
  auto cfc_text = [&](int cfc, const std::string& note) {
    return filter ? "CFC " + std::to_string(cfc) + note : std::string("unfiltered");
  };
  CriteriaOptions options;
  options.filter = filter;
  options.from = interval.from;
  options.to = interval.to;
  const CriteriaResult result = EvaluateCriteria(run, options);
  Report report;
  report.Text(run.source +
              (filter ? " (SAE J211 classes per channel; --no-filter for raw)" : " (unfiltered)") +
              "\n");
  report.Raw("file", run.source);

  if (const auto& h = result.head) {
    report.Section("head " + std::string(h->channels.size() > 1 ? "resultant of " : "") +
                       ChannelLabels(h->channels) + ", " + cfc_text(1000, h->note),
                   "head");
    report.Member("channels", ChannelLabels(h->channels));
    report.Member("cfc", filter ? DocValue(1000) : DocValue());
    report.Line("peak", Num(h->peak.value, "%.2f") + " g at " + Num(h->peak.time, "%.5f") + " s");
    report.Member("peak_g", h->peak.value);
    report.Line(WindowName(kHic15Window), HicText(h->hic15));
    report.Member("hic15", HicJson(h->hic15));
    report.Line(WindowName(kHic36Window), HicText(h->hic36));
    report.Member("hic36", HicJson(h->hic36));
    report.Line("HIC (unlimited window)", HicText(h->hic));
    report.Member("hic", HicJson(h->hic));
    if (h->hic_interval) {
      report.Line("HIC (--from/--to)", HicText(*h->hic_interval));
      report.Member("hic_interval", HicJson(*h->hic_interval));
    }
    report.Line("SI (Gadd)", Num(h->si, "%.2f"));
    report.Member("si", h->si);
    if (h->clip_cumulative) {
      report.Line("3 ms clip, cumulative", Num(*h->clip_cumulative, "%.2f") + " g");
      report.Line("3 ms clip, continuous", Num(*h->clip_continuous, "%.2f") + " g");
      report.Member("clip3ms_cumulative_g", *h->clip_cumulative);
      report.Member("clip3ms_continuous_g", *h->clip_continuous);
    }
  }
  if (const auto& c = result.chest) {
    report.Section("chest " + std::string(c->channels.size() > 1 ? "resultant of " : "") +
                       ChannelLabels(c->channels) + ", " + cfc_text(180, c->note),
                   "chest");
    report.Member("channels", ChannelLabels(c->channels));
    report.Line("peak", Num(c->peak.value, "%.2f") + " g at " + Num(c->peak.time, "%.5f") + " s");
    report.Member("peak_g", c->peak.value);
    report.Line("3 ms clip, cumulative", Num(c->clip_cumulative, "%.2f") + " g");
    report.Line("3 ms clip, continuous", Num(c->clip_continuous, "%.2f") + " g");
    report.Member("clip3ms_cumulative_g", c->clip_cumulative);
    report.Member("clip3ms_continuous_g", c->clip_continuous);
  }
  if (const auto& d = result.dri) {
    report.Section(
        "spine: " + ChannelLabel(*d->channel) + " (upward = -z), " + cfc_text(180, d->note), "dri");
    report.Member("channel", ChannelLabel(*d->channel));
    report.Line("DRI", Num(d->dri.dri, "%.2f") + " at " + Num(d->dri.time, "%.5f") + " s");
    report.Member("dri", d->dri.dri);
    report.Member("t", d->dri.time);
  }
  if (const auto& l = result.lumbar) {
    const double compression = l->load.peak.value;
    report.Section("lumbar: " + ChannelLabel(*l->load.channel) + " (compression = -Fz), " +
                       cfc_text(600, l->note),
                   "lumbar");
    report.Line("peak compression", Lb(compression) + " (" + Num(compression, "%.0f") + " N) at " +
                                        Num(l->load.peak.time, "%.5f") + " s");
    report.Member("compression_lb", compression / kPoundForce);
    report.Member("t", l->load.peak.time);
  }
  if (const auto& s = result.straps) {
    std::vector<const Channel*> channels;
    for (const LoadPeak& p : s->straps) channels.push_back(p.channel);
    report.Section(
        "upper-torso straps: " + ChannelLabels(channels) + " (tension), " + cfc_text(60, s->note),
        "straps");
    DocValue peaks = DocValue::Array();
    for (const LoadPeak& p : s->straps) {
      report.Line(ChannelLabel(*p.channel),
                  Lb(p.peak.value) + " at " + Num(p.peak.time, "%.5f") + " s");
      peaks.Add(p.peak.value / kPoundForce);
    }
    report.Member("tension_lb", peaks);
    if (s->total) {
      report.Line("total", Lb(s->total->value) + " at " + Num(s->total->time, "%.5f") + " s");
      report.Member("total_lb", s->total->value / kPoundForce);
    }
  }
  if (const auto& f = result.femurs) {
    std::vector<const Channel*> channels;
    for (const LoadPeak& p : f->femurs) channels.push_back(p.channel);
    report.Section(
        "femurs: " + ChannelLabels(channels) + " (compression = -Fz), " + cfc_text(600, f->note),
        "femur");
    DocValue peaks = DocValue::Array();
    for (const LoadPeak& p : f->femurs) {
      report.Line(ChannelLabel(*p.channel),
                  Lb(p.peak.value) + " at " + Num(p.peak.time, "%.5f") + " s");
      peaks.Add(p.peak.value / kPoundForce);
    }
    report.Member("compression_lb", peaks);
  }

  if (const auto& n = result.neck) {
    std::vector<const Channel*> channels{n->moment};
    if (n->axial) channels.push_back(n->axial);
    if (n->shear) channels.push_back(n->shear);
    report.Section("upper neck: " + ChannelLabels(channels) + " (flexion = +My, tension = +Fz), " +
                       cfc_text(600, n->note),
                   "neck");
    const double lb_ft = kPoundForce * kFoot;
    auto moment = [&](const char* label, const char* key, const Peak& p, double tolerance,
                      bool pass) {
      report.Line(label, Num(p.value / lb_ft, "%.1f") + " lb·ft (" + Num(p.value, "%.0f") +
                             " N·m) at " + Num(p.time, "%.5f") + " s; " + (pass ? "<= " : "> ") +
                             Num(tolerance, "%g") + " lb·ft  " + (pass ? "pass" : "FAIL"));
      report.Member(key, DocValue::Object()
                             .Set("lb_ft", p.value / lb_ft)
                             .Set("t", p.time)
                             .Set("tolerance_lb_ft", tolerance)
                             .Set("pass", pass));
    };
    moment("flexion moment", "flexion", n->flexion, kNeckFlexionToleranceLbFt, n->flexion_pass);
    moment("extension moment", "extension", n->extension, kNeckExtensionToleranceLbFt,
           n->extension_pass);
    if (n->axial) {
      report.Line("tension", Lb(n->tension.value) + " at " + Num(n->tension.time, "%.5f") + " s");
      report.Line("compression",
                  Lb(n->compression.value) + " at " + Num(n->compression.time, "%.5f") + " s");
      report.Member("tension_lb", n->tension.value / kPoundForce);
      report.Member("compression_lb", n->compression.value / kPoundForce);
    }
    if (n->shear) {
      report.Line("shear",
                  Lb(n->shear_peak.value) + " at " + Num(n->shear_peak.time, "%.5f") + " s");
      report.Member("shear_lb", n->shear_peak.value / kPoundForce);
    }
    report.Line("tolerances", "the seed report's (FAA 1993, SOM-LA/TA), not FAR limits");
  }

  if (!result.checks.empty()) {
    bool pass = true;
    DocValue list = DocValue::Array();
    report.Section(std::string("FAR 25.562(c) / 23.562(c)") +
                       (result.far.hic && !(interval.from || interval.to)
                            ? " (HIC over the whole record; --from/--to for the head contact)"
                            : ""),
                   "far");
    for (const FarCheck& c : result.checks) {
      pass = pass && c.pass;
      const std::string unit = c.unit.empty() ? "" : " " + c.unit;
      report.Line(c.measure, Num(c.value, "%.1f") + unit + (c.pass ? " <= " : " > ") +
                                 Num(c.limit, "%g") + unit + (c.pass ? "  pass" : "  FAIL"));
      list.Add(DocValue::Object()
                   .Set("measure", c.measure)
                   .Set("value", c.value)
                   .Set("limit", c.limit)
                   .Set("unit", c.unit)
                   .Set("pass", c.pass));
    }
    report.Line("overall", pass ? "pass" : "FAIL");
    report.Member("checks", list);
    report.Member("pass", pass);
  }
  out << (a.Has("--json") ? report.Json() : report.TextOut());
  return 0;
}

// ---------------------------------------------------------------------------------------------

std::vector<Flag> PaddingFlags() {
  return {{"--mass", true},      {"--speed", true}, {"--speeds", true},
          {"--stiffness", true}, {"--table", true}, {"--window", true},
          {"--hic-limit", true}, {"--units", true}, {"--csv", false}};
}

namespace {

struct UnitFactor {
  std::string_view unit;
  double factor;  // to SI
};

// "10lb", "4.5 kg": a number and one of the units, required.
double ParseQuantity(const std::string& flag, const std::string& text,
                     std::initializer_list<UnitFactor> units, const char* example) {
  std::string names;
  for (const UnitFactor& u : units) {
    names += (names.empty() ? "" : ", ") + std::string(u.unit);
    const std::string_view s = text;
    if (s.size() > u.unit.size() && s.ends_with(u.unit)) {
      const auto v = ParseDouble(s.substr(0, s.size() - u.unit.size()));
      if (v && std::isfinite(*v) && *v > 0) return *v * u.factor;
    }
  }
  throw UsageError(flag + " needs a number greater than 0 with a unit (" + names + "), e.g. " +
                   example + ", got '" + text + "'");
}

constexpr double kFtps = 0.3048;
const std::initializer_list<UnitFactor> kSpeedUnits = {
    {"ft/s", kFtps}, {"m/s", 1}, {"km/h", 1 / 3.6}, {"mph", 0.44704}};

}  // namespace

int PaddingCommand(const Arguments& a, std::ostream& out) {
  if (!a.positional.empty()) throw UsageError("unexpected argument '" + a.positional[0] + "'");
  // The 50th-percentile head of the reference deck (9.29 lb) unless given.
  const double mass = a.Value("--mass") ? ParseQuantity("--mass", *a.Value("--mass"),
                                                        {{"kg", 1}, {"lb", 0.45359237}}, "10lb")
                                        : 9.29 * 0.45359237;
  std::vector<double> speeds;
  if (a.Value("--speed") && a.Value("--speeds"))
    throw UsageError("give --speed or --speeds, not both");
  if (const auto* v = a.Value("--speed")) {
    speeds.push_back(ParseQuantity("--speed", *v, kSpeedUnits, "30ft/s"));
  } else if (const auto* r = a.Value("--speeds")) {
    // A:B:STEP followed by the unit: "10:40:5ft/s".
    const auto parts = Split(*r, ':');
    if (parts.size() != 3)
      throw UsageError("--speeds needs FROM:TO:STEP with a unit, e.g. 10:40:5ft/s, got '" + *r +
                       "'");
    const std::string last(parts[2]);
    std::string unit;
    for (const UnitFactor& u : kSpeedUnits)
      if (last.ends_with(u.unit)) unit = u.unit;
    const double step = ParseQuantity("--speeds", last, kSpeedUnits, "10:40:5ft/s");
    const double from =
        ParseQuantity("--speeds", std::string(parts[0]) + unit, kSpeedUnits, "10:40:5ft/s");
    const double to =
        ParseQuantity("--speeds", std::string(parts[1]) + unit, kSpeedUnits, "10:40:5ft/s");
    if (to < from) throw UsageError("--speeds: TO is below FROM in '" + *r + "'");
    if ((to - from) / step > 1000) throw UsageError("--speeds: more than 1000 speeds");
    for (int k = 0; from + k * step <= to * (1 + 1e-12); ++k) speeds.push_back(from + k * step);
  } else {
    throw UsageError("'padding' needs --speed V (e.g. 30ft/s) or --speeds FROM:TO:STEP");
  }
  const double window = a.Value("--window") ? ParseWindow(*a.Value("--window")) : kUnlimitedWindow;
  const double limit =
      a.Value("--hic-limit") ? ParsePositive("--hic-limit", *a.Value("--hic-limit")) : 1000;
  const bool si = a.Value("--units") &&
                  ParseChoice<bool>("--units", *a.Value("--units"), {{"us", false}, {"si", true}});
  const bool csv = a.Has("--csv");
  if (a.Value("--stiffness") && a.Value("--table"))
    throw UsageError("give --stiffness or --table, not both");

  // Output units.
  const double speed_unit = si ? 1 : kFtps;
  const double stiffness_unit = si ? 1e3 : kPoundForce / kInch;
  const double length_unit = si ? 1e-3 : kInch;
  const std::string sp = si ? "m/s" : "ft/s", st = si ? "N/mm" : "lb/in", ln = si ? "mm" : "in";

  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  auto impact_cells = [&](const PaddingImpact& r, std::vector<std::string>* row) {
    row->push_back(Num(r.peak_g, "%.1f"));
    row->push_back(Num(r.duration * 1e3, "%.2f"));
    row->push_back(Num(r.max_crush / length_unit, "%.3f"));
    row->push_back(Num(r.hic, "%.1f"));
  };
  const std::vector<std::string> impact_header = {
      "peak_g", "duration_ms", "crush_" + ln,
      WindowName(window) == "HIC" ? std::string("hic") : "hic_" + Num(window * 1e3, "%g") + "ms"};
  std::string title;
  if (const auto* k = a.Value("--stiffness")) {
    const double stiffness = ParseQuantity(
        "--stiffness", *k,
        {{"lb/in", StiffnessToNewtonsPerMetre("lb/in")}, {"N/mm", 1e3}, {"kN/m", 1e3}, {"N/m", 1}},
        "500lb/in");
    title =
        "head strike on linear padding of " + Num(stiffness / stiffness_unit, "%.4g") + " " + st;
    header = {"speed_" + sp};
    header.insert(header.end(), impact_header.begin(), impact_header.end());
    for (double v : speeds) {
      std::vector<std::string> row = {Num(v / speed_unit, "%.2f")};
      impact_cells(PaddingResponse(mass, stiffness, v, window), &row);
      rows.push_back(std::move(row));
    }
  } else if (const auto* file = a.Value("--table")) {
    const std::vector<PaddingRow> pads = ReadPaddingCsv(*file);
    title = "padding table " + *file + " against HIC " + Num(limit, "%g") + " and bottoming out";
    header = {"name", "stiffness_" + st, "thickness_" + ln, "speed_" + sp};
    header.insert(header.end(), impact_header.begin(), impact_header.end());
    header.push_back("verdict");
    for (double v : speeds)
      for (const PaddingRow& p : pads) {
        const PaddingVerdict verdict =
            CheckPadding({p.name, p.stiffness, p.thickness}, mass, v, limit, window);
        std::vector<std::string> row = {p.name, Num(p.stiffness / stiffness_unit, "%.4g"),
                                        Num(p.thickness / length_unit, "%.3f"),
                                        Num(v / speed_unit, "%.2f")};
        impact_cells(verdict.impact, &row);
        row.push_back(verdict.pass                               ? "pass"
                      : verdict.bottoms_out && !verdict.hic_pass ? "fail: HIC, bottoms out"
                      : verdict.bottoms_out                      ? "fail: bottoms out"
                                                                 : "fail: HIC");
        rows.push_back(std::move(row));
      }
  } else {
    title = "allowable padding stiffness for HIC " + Num(limit, "%g");
    header = {"speed_" + sp, "stiffness_" + st};
    header.insert(header.end(), impact_header.begin(), impact_header.end());
    for (double v : speeds) {
      const double allowed = AllowableStiffness(mass, v, limit, window);
      std::vector<std::string> row = {Num(v / speed_unit, "%.2f"),
                                      Num(allowed / stiffness_unit, "%.4g")};
      impact_cells(PaddingResponse(mass, allowed, v, window), &row);
      rows.push_back(std::move(row));
    }
  }
  if (csv) {
    auto line = [&](const std::vector<std::string>& cells) {
      for (std::size_t c = 0; c < cells.size(); ++c) out << (c ? "," : "") << CsvField(cells[c]);
      out << "\n";
    };
    line(header);
    for (const auto& row : rows) line(row);
    return 0;
  }
  out << title << "; head mass " << Num(mass / 0.45359237, "%.2f") << " lb (" << Num(mass, "%.2f")
      << " kg)" << (std::isinf(window) ? ", HIC over the whole contact" : ", " + WindowName(window))
      << "\n";
  std::vector<std::size_t> width(header.size());
  for (std::size_t c = 0; c < header.size(); ++c) {
    width[c] = header[c].size();
    for (const auto& row : rows) width[c] = std::max(width[c], row[c].size());
  }
  auto line = [&](const std::vector<std::string>& cells) {
    std::string s;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      // Names and verdicts left-aligned, numbers right-aligned.
      const bool left = header[c] == "name" || header[c] == "verdict";
      const std::string pad(width[c] - cells[c].size(), ' ');
      s += (c ? "  " : "") + (left ? cells[c] + pad : pad + cells[c]);
    }
    while (!s.empty() && s.back() == ' ') s.pop_back();
    out << s << "\n";
  };
  line(header);
  for (const auto& row : rows) line(row);
  return 0;
}

}  // namespace crashreel::cli
