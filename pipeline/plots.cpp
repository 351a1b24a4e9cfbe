#include "pipeline/plots.hpp"

#include <cmath>
#include <cstdio>

#include "sim/injury/cfc.hpp"
#include "sim/injury/hic.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel::pipeline {
namespace {

std::string Format(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

std::string Join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

// Edit distance, for "did you mean".
std::size_t Distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// "an acceleration", "a force".
std::string Article(Quantity q) {
  const std::string name(QuantityName(q));
  return (std::string("aeiou").find(name[0]) != std::string::npos ? "an " : "a ") + name;
}

struct Signal {
  std::vector<double> t, y;  // SI
  Quantity quantity = Quantity::kDimensionless;
  std::string name;
};

std::vector<double> Filter(const Channel& c, int cfc, const std::string& run) {
  if (cfc == 0) return c.values;
  const std::string what = run + ": CFC " + std::to_string(cfc) + " filtering of " + c.name;
  const double dt = injury::UniformInterval(c.times(), what.c_str());
  return injury::CfcFilter(c.values, dt, cfc);
}

Signal Pick(const Run& run, const std::string& name, int cfc, const std::string& label) {
  if (const Channel* c = run.FindChannel(name))
    return {{c->times().begin(), c->times().end()}, Filter(*c, cfc, label), c->quantity, c->name};
  // A resultant from the components the run has.
  if (name.size() > 3 && name.ends_with("_ar")) {
    const std::string base = name.substr(0, name.size() - 3);
    std::vector<const Channel*> parts;
    for (const char* axis : {"_ax", "_ay", "_az"})
      if (const Channel* c = run.FindChannel(base + axis)) parts.push_back(c);
    if (!parts.empty()) {
      for (const Channel* c : parts)
        if (c->time != parts[0]->time || c->quantity != parts[0]->quantity)
          throw Error(label + ": " + name + ": the components of " + base +
                      " are sampled differently; plot them one by one");
      std::vector<std::vector<double>> filtered;
      for (const Channel* c : parts) filtered.push_back(Filter(*c, cfc, label));
      std::vector<std::span<const double>> spans(filtered.begin(), filtered.end());
      return {{parts[0]->times().begin(), parts[0]->times().end()},
              injury::Resultant(spans),
              parts[0]->quantity,
              name};
    }
  }
  std::string message = label + " has no channel '" + name + "'";
  std::string nearest;
  std::size_t best = 4;
  std::vector<std::string> candidates;
  for (const Channel& c : run.channels) {
    candidates.push_back(c.name);
    // The resultants Pick forms, too.
    if (c.name.size() > 3 &&
        (c.name.ends_with("_ax") || c.name.ends_with("_ay") || c.name.ends_with("_az")))
      candidates.push_back(c.name.substr(0, c.name.size() - 3) + "_ar");
  }
  for (const std::string& c : candidates)
    if (const std::size_t d = Distance(name, c); d < best) best = d, nearest = c;
  if (!nearest.empty()) message += " (did you mean '" + nearest + "'?)";
  throw Error(message);
}

}  // namespace

std::string PlotUnits::Of(Quantity q) const {
  switch (q) {
    case Quantity::kAcceleration:
      return si ? "mps2" : "g";
    case Quantity::kForce:
      return si ? "N" : "lb";
    case Quantity::kMoment:
      return si ? "Nm" : "inlb";
    case Quantity::kLength:
      return si ? "mm" : "in";
    case Quantity::kVelocity:
      return si ? "mps" : "ftps";
    case Quantity::kAngle:
      return "deg";
    case Quantity::kAngularVelocity:
      return "degps";
    default:
      return std::string(SiUnit(q));
  }
}

render::Plot BuildChannelPlot(const ChannelPlotSpec& spec, const std::vector<LabelledRun>& runs,
                              const PlotUnits& units, std::optional<double> from,
                              std::optional<double> to) {
  CRASHREEL_ASSERT(!spec.channels.empty() && !runs.empty());
  render::Plot plot;
  plot.title = spec.title.empty() ? Join(spec.channels) : spec.title;
  plot.t_min = from;
  plot.t_max = to;
  std::optional<Quantity> quantity;
  std::string unit;
  const bool several_runs = runs.size() > 1, several_channels = spec.channels.size() > 1;
  for (const LabelledRun& r : runs) {
    for (const std::string& name : spec.channels) {
      Signal s = Pick(*r.run, name, spec.cfc, r.run->source.empty() ? r.label : r.run->source);
      if (!quantity) {
        quantity = s.quantity;
        unit = units.Of(s.quantity);
      } else if (*quantity != s.quantity) {
        throw Error(r.label + ": " + name + " is " + Article(s.quantity) +
                    ", the plot's first channel " + Article(*quantity) +
                    ": put them in separate plots (one --channels each)");
      }
      const double scale = ParseUnit(unit)->to_si;
      render::PlotSeries series;
      series.label = several_runs && several_channels ? r.label + ": " + name
                     : several_runs                   ? r.label
                                                      : name;
      series.t = s.t;
      series.y.resize(s.y.size());
      for (std::size_t k = 0; k < s.y.size(); ++k) series.y[k] = s.y[k] / scale;
      // Runs after the first are dashed when channels tell the colours apart.
      series.dashed = several_runs && several_channels && &r != &runs.front();
      // HIC window on a head acceleration resultant (the first such series of each run).
      const bool head = name.rfind("head_a", 0) == 0 && s.quantity == Quantity::kAcceleration;
      if (head && spec.hic_window > 0 && series.t.size() >= 2) {
        std::vector<double> g = series.y;
        if (unit != "g")
          for (double& v : g) v *= scale / kStandardGravity;
        injury::HicOptions o;
        o.window = spec.hic_window;
        const injury::HicResult h = injury::Hic(series.t, g, o);
        if (h.found) {
          const std::string window_name =
              std::isinf(spec.hic_window) ? "HIC" : "HIC" + Format("%g", spec.hic_window * 1000);
          const std::string text = window_name + " " + Format("%.0f", h.hic);
          // The note (upper left) states the window; the band itself is labelled only when
          // several runs' windows must be told apart (a label beside one band crossed the curve
          // and the tick lines after it).
          render::PlotBand band{h.t1, h.t2, several_runs ? r.label + ": " + text : ""};
          // With several runs, each window in its run's colour.
          if (several_runs) {
            band.color = render::PaletteColor(plot.series.size());
            band.alpha = 0.22;
          }
          plot.bands.push_back(band);
          plot.notes.push_back((several_runs ? r.label + ": " : std::string()) + text + " (" +
                               Format("%.1f", h.t1 * 1000) + "-" + Format("%.1f", h.t2 * 1000) +
                               " ms)");
        }
      }
      plot.series.push_back(std::move(series));
    }
    if (spec.events)
      for (const Event& e : r.run->events) {
        std::string label = e.name;
        for (char& c : label)
          if (c == '_') c = ' ';
        label += " " + Format("%.0f", e.time * 1000) + " ms";
        plot.markers.push_back({e.time, several_runs ? r.label + ": " + label : label});
      }
  }
  plot.y_label = std::string(QuantityName(*quantity)) + " (" + unit + ")";
  return plot;
}

}  // namespace crashreel::pipeline
