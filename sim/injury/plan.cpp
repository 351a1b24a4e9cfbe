#include "sim/injury/plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/kinematics/error.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel::injury {
namespace {

std::string Num(double v, const char* format) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

bool SameTimes(const Channel& a, const Channel& b) {
  return a.time == b.time || a.time->times == b.time->times;
}

std::string Rate(const Channel& c) {
  if (c.time->interval > 0) return Num(1e-3 / c.time->interval, "%g") + " kHz";
  return std::to_string(c.time->times.size()) + " non-uniform samples";
}

}  // namespace

std::string ChannelLabel(const Channel& c) {
  if (c.code.empty()) return c.name + "_" + c.unit_of_origin;
  if (c.name == c.code) return c.code;
  return c.name + " " + c.code;
}

std::string ChannelLabels(const std::vector<const Channel*>& channels) {
  std::string s;
  for (const Channel* c : channels) s += (s.empty() ? "" : ", ") + ChannelLabel(*c);
  return s;
}

std::vector<const Channel*> AccelerationComponents(const Run& run, const std::string& prefix) {
  std::vector<const Channel*> parts;
  for (const char* axis : {"_ax", "_ay", "_az"})
    if (const Channel* c = run.FindChannel(prefix + axis);
        c && c->quantity == Quantity::kAcceleration)
      parts.push_back(c);
  return parts;
}

std::vector<double> ForCriterion(const Channel& c, int cfc, CfcConstant constant) {
  std::vector<double> v = c.quantity == Quantity::kAcceleration ? c.In("g") : c.values;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]))
      throw Error(c.source, 0,
                  ChannelLabel(c) + ": sample " + std::to_string(k + 1) +
                      " (t = " + Num(c.times()[k], "%.6g") +
                      " s) is missing (NOVALUE); a criterion needs every sample");
  // Already at this class, narrower, or of unknown class: never filtered twice.
  if (cfc == 0 || c.cfc == cfc || c.cfc < 0 || (c.cfc > 0 && c.cfc < cfc)) return v;
  const std::string what = c.source + ": CFC filtering of " + ChannelLabel(c);
  const double dt = UniformInterval(c.times(), what.c_str());
  CfcOptions o;
  o.constant = constant;
  return CfcFilter(v, dt, cfc, o);
}

std::string SourceFilterNote(const std::vector<const Channel*>& channels, int cfc) {
  if (cfc == 0) return "";
  std::string note;
  auto add = [&note](const std::string& s) {
    if (note.find(s) == std::string::npos) note += (note.empty() ? "" : "; ") + s;
  };
  for (const Channel* c : channels) {
    if (c->cfc == cfc)
      add("CFC " + std::to_string(cfc) + " at the source");
    else if (c->cfc > 0 && c->cfc < cfc)
      add("CFC " + std::to_string(c->cfc) + " at the source, narrower: used as is");
    else if (c->cfc < 0)
      add("prefiltered at the source: used as is");
  }
  return note.empty() ? "" : " (" + note + ")";
}

void RequireOneTimeBase(const std::vector<const Channel*>& channels, const std::string& what) {
  for (const Channel* c : channels)
    if (!SameTimes(*channels[0], *c))
      throw Error(c->source, 0,
                  what + ": " + ChannelLabel(*channels[0]) + " (" + Rate(*channels[0]) + ") and " +
                      ChannelLabel(*c) + " (" + Rate(*c) +
                      ") are sampled differently; crashreel does not resample: use one channel "
                      "(hic --column) or resample at the source");
}

std::vector<double> Combine(const std::vector<const Channel*>& parts, int cfc,
                            CfcConstant constant) {
  RequireOneTimeBase(parts, "a resultant");
  std::vector<std::vector<double>> filtered;
  for (const Channel* c : parts) filtered.push_back(ForCriterion(*c, cfc, constant));
  if (filtered.size() == 1) return filtered[0];
  std::vector<std::span<const double>> spans(filtered.begin(), filtered.end());
  return Resultant(spans);
}

Peak MaxOf(std::span<const double> t, std::span<const double> v, double sign) {
  Peak p{sign * v[0], t[0]};
  for (std::size_t k = 1; k < v.size(); ++k)
    if (sign * v[k] > p.value) p = {sign * v[k], t[k]};
  return p;
}

CriteriaResult EvaluateCriteria(const Run& run, const CriteriaOptions& options) {
  CriteriaResult out;
  auto cfc_of = [&](int cfc) { return options.filter ? cfc : 0; };
  const bool interval = options.from || options.to;

  // Head: HIC, SI, clips of the resultant (CFC 1000).
  if (const auto head = AccelerationComponents(run, "head"); !head.empty()) {
    HeadCriteria h;
    h.channels = head;
    h.cfc = cfc_of(1000);
    h.note = SourceFilterNote(head, h.cfc);
    const std::vector<double> r = Combine(head, h.cfc);
    const std::span<const double> t = head[0]->times();
    h.peak = MaxOf(t, r, 1);
    h.hic15 = Hic(t, r, HicOptions{kHic15Window, {}, {}});
    h.hic36 = Hic(t, r, HicOptions{kHic36Window, {}, {}});
    h.hic = Hic(t, r, HicOptions{kUnlimitedWindow, {}, {}});
    if (interval) {
      try {
        h.hic_interval = Hic(t, r, HicOptions{kUnlimitedWindow, options.from, options.to});
      } catch (const Error& e) {
        throw Error(run.source, 0, e.what());
      }
      out.far.hic = h.hic_interval->hic;
    } else {
      out.far.hic = h.hic.hic;
    }
    h.si = SeverityIndex(t, r);
    if (t.back() - t.front() >= kClipDuration) {
      h.clip_cumulative = ClipCumulative(t, r);
      h.clip_continuous = ClipContinuous(t, r);
    }
    out.head = std::move(h);
  }

  // Chest: 3 ms clips of the resultant (CFC 180).
  if (const auto chest = AccelerationComponents(run, "chest");
      !chest.empty() && chest[0]->times().back() - chest[0]->times().front() >= kClipDuration) {
    ChestCriteria c;
    c.channels = chest;
    c.cfc = cfc_of(180);
    c.note = SourceFilterNote(chest, c.cfc);
    const std::vector<double> r = Combine(chest, c.cfc);
    const std::span<const double> t = chest[0]->times();
    c.peak = MaxOf(t, r, 1);
    c.clip_cumulative = ClipCumulative(t, r);
    c.clip_continuous = ClipContinuous(t, r);
    out.chest = std::move(c);
  }

  // DRI from the pelvis (or seat) vertical acceleration; z is down (SAE J211), so the upward
  // acceleration that compresses the spine is -az.
  for (const char* name : {"pelvis_az", "seat_az"}) {
    const Channel* c = run.FindChannel(name);
    if (!c || c->quantity != Quantity::kAcceleration) continue;
    DriCriteria d;
    d.channel = c;
    d.cfc = cfc_of(180);
    d.note = SourceFilterNote({c}, d.cfc);
    std::vector<double> up = ForCriterion(*c, d.cfc);
    for (double& v : up) v = -v;
    d.dri = Dri(c->times(), up);
    out.dri = d;
    break;
  }

  // Loads: SAE J211 signs (tension positive), so compression is -Fz.
  std::vector<const Channel*> straps, femurs;
  for (const Channel& c : run.channels) {
    if (c.quantity != Quantity::kForce) continue;
    if (c.name.starts_with("torso_strap")) straps.push_back(&c);
    if (c.name.starts_with("femur") && c.name.ends_with("_fz")) femurs.push_back(&c);
  }
  if (const Channel* lumbar = run.FindChannel("lumbar_fz");
      lumbar && lumbar->quantity == Quantity::kForce) {
    LumbarCriteria l;
    l.cfc = cfc_of(600);
    l.note = SourceFilterNote({lumbar}, l.cfc);
    const Peak p = MaxOf(lumbar->times(), ForCriterion(*lumbar, l.cfc), -1);
    l.load = {lumbar, {std::max(p.value, 0.0), p.time}};
    out.far.lumbar_compression_lb = l.load.peak.value / kPoundForce;
    out.lumbar = l;
  }
  if (!straps.empty()) {
    StrapCriteria s;
    s.cfc = cfc_of(60);
    s.note = SourceFilterNote(straps, s.cfc);
    if (straps.size() == 2) RequireOneTimeBase(straps, "the total of the two straps");
    std::vector<double> total(straps[0]->values.size(), 0.0);
    for (const Channel* c : straps) {
      const std::vector<double> v = ForCriterion(*c, s.cfc);
      if (straps.size() == 2)
        for (std::size_t k = 0; k < v.size(); ++k) total[k] += v[k];
      const Peak p = MaxOf(c->times(), v, 1);
      s.straps.push_back({c, p});
      out.far.strap_tension_lb.push_back(p.value / kPoundForce);
    }
    if (straps.size() == 2) {
      s.total = MaxOf(straps[0]->times(), total, 1);
      out.far.dual_strap_total_lb = s.total->value / kPoundForce;
    }
    out.straps = std::move(s);
  }
  if (!femurs.empty()) {
    FemurCriteria f;
    f.cfc = cfc_of(600);
    f.note = SourceFilterNote(femurs, f.cfc);
    for (const Channel* c : femurs) {
      const Peak p = MaxOf(c->times(), ForCriterion(*c, f.cfc), -1);
      f.femurs.push_back({c, {std::max(p.value, 0.0), p.time}});
      out.far.femur_compression_lb.push_back(std::max(p.value, 0.0) / kPoundForce);
    }
    out.femurs = std::move(f);
  }
  if (const Channel* my = run.FindChannel("neck_upper_my");
      my && my->quantity == Quantity::kMoment) {
    NeckCriteria n;
    n.moment = my;
    auto force = [&](const char* name) -> const Channel* {
      const Channel* c = run.FindChannel(name);
      return c && c->quantity == Quantity::kForce ? c : nullptr;
    };
    n.axial = force("neck_upper_fz");
    n.shear = force("neck_upper_fx");
    n.cfc = cfc_of(600);
    std::vector<const Channel*> used{my};
    if (n.axial) used.push_back(n.axial);
    if (n.shear) used.push_back(n.shear);
    n.note = SourceFilterNote(used, n.cfc);
    const std::vector<double> m = ForCriterion(*my, n.cfc);
    n.flexion = MaxOf(my->times(), m, 1);
    n.extension = MaxOf(my->times(), m, -1);
    n.flexion.value = std::max(n.flexion.value, 0.0);
    n.extension.value = std::max(n.extension.value, 0.0);
    const double lb_ft = kPoundForce * kFoot;
    n.flexion_pass = n.flexion.value <= kNeckFlexionToleranceLbFt * lb_ft;
    n.extension_pass = n.extension.value <= kNeckExtensionToleranceLbFt * lb_ft;
    if (n.axial) {
      const std::vector<double> f = ForCriterion(*n.axial, n.cfc);
      n.tension = MaxOf(n.axial->times(), f, 1);
      n.compression = MaxOf(n.axial->times(), f, -1);
      n.tension.value = std::max(n.tension.value, 0.0);
      n.compression.value = std::max(n.compression.value, 0.0);
    }
    if (n.shear) {
      std::vector<double> f = ForCriterion(*n.shear, n.cfc);
      for (double& v : f) v = std::abs(v);
      n.shear_peak = MaxOf(n.shear->times(), f, 1);
    }
    out.neck = n;
  }
  if (!out.head && !out.chest && !out.dri && !out.lumbar && !out.straps && !out.femurs && !out.neck)
    throw Error(run.source, 0,
                "no channel allows a criterion (expected head_ax/ay/az or chest_ax/ay/az "
                "accelerations, pelvis_az or seat_az, lumbar_fz, torso_strap*, femur*_fz forces, "
                "neck_upper_my)");
  out.checks = FarChecks(out.far);
  return out;
}

}  // namespace crashreel::injury
