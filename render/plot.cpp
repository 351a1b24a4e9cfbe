#include "render/plot.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "sim/kinematics/error.hpp"

namespace crashreel::render {
namespace {

// Tableau-like palette, distinct in print and on screen.
const Eigen::Vector3f kPalette[] = {
    {0.12f, 0.47f, 0.71f}, {0.84f, 0.37f, 0.00f}, {0.17f, 0.63f, 0.17f},
    {0.58f, 0.40f, 0.74f}, {0.55f, 0.34f, 0.29f}, {0.89f, 0.47f, 0.76f},
};

Eigen::Vector3f ColorOf(const PlotSeries& s, std::size_t index) {
  return s.color.value_or(PaletteColor(index));
}

void SetColor(cairo_t* cr, const Eigen::Vector3f& c, double alpha = 1) {
  cairo_set_source_rgba(cr, c.x(), c.y(), c.z(), alpha);
}

std::string TickText(double v) {
  char buffer[32];
  // Round-off such as 0.30000000000000004 prints as 0.3; -0 as 0.
  if (std::abs(v) < 1e-12) v = 0;
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool Empty() const { return !(lo <= hi); }
};

// Cairo's toy text API: DejaVu Sans through fontconfig (fonts-dejavu-core).
void Font(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double TextWidth(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return e.x_advance;
}

// Text with its anchor: h 0 left, 0.5 centre, 1 right; baseline at y.
void Text(cairo_t* cr, const std::string& text, double x, double y, double h = 0) {
  cairo_move_to(cr, x - h * TextWidth(cr, text), y);
  cairo_show_text(cr, text.c_str());
}

// An axis's range: the data with a margin, out to nice ticks; a given end is kept.
void NiceRange(const Range& data, const std::optional<double>& given_lo,
               const std::optional<double>& given_hi, double* out_lo, double* out_hi) {
  double lo = given_lo.value_or(data.lo), hi = given_hi.value_or(data.hi);
  if (!(hi > lo)) lo -= 0.5, hi += 0.5;
  // Headroom, so a peak does not run along the axes' edge; noise just below zero (a signal that
  // starts at rest) does not move the axis down a whole tick.
  const double room = 0.04 * (hi - lo);
  if (!given_hi) hi += room;
  if (!given_lo) {
    if ((lo >= 0 && lo < 0.1 * (hi - lo)) || (lo < 0 && -lo < 0.01 * (hi - lo)))
      lo = 0;
    else
      lo -= room;
  }
  if (!given_lo || !given_hi) {
    const std::vector<double> ticks = NiceTicks(lo, hi, 5);
    const double step = ticks.size() >= 2 ? ticks[1] - ticks[0] : (hi - lo);
    if (!given_lo) lo = std::floor(lo / step + 1e-9) * step;
    if (!given_hi) hi = std::ceil(hi / step - 1e-9) * step;
  }
  *out_lo = lo;
  *out_hi = hi;
}

void Draw(cairo_t* cr, const Plot& plot, const PlotArea& area, const PlotStyle& style,
          bool pixels) {
  const PlotFrame f = LayoutPlot(plot, area, style);
  const PlotArea& ax = f.axes;
  // Pixel-exact hairlines in images: centres of pixel columns and rows.
  const auto crisp = [&](double v) { return pixels ? std::floor(v) + 0.5 : v; };

  SetColor(cr, style.background);
  cairo_rectangle(cr, area.x, area.y, area.width, area.height);
  cairo_fill(cr);

  // Grid and shaded intervals, under the data.
  cairo_set_line_width(cr, 1);
  SetColor(cr, style.grid);
  for (double t : f.t_ticks) {
    cairo_move_to(cr, crisp(f.X(t)), ax.y);
    cairo_line_to(cr, crisp(f.X(t)), ax.y + ax.height);
  }
  for (double v : f.y_ticks) {
    cairo_move_to(cr, ax.x, crisp(f.Y(v)));
    cairo_line_to(cr, ax.x + ax.width, crisp(f.Y(v)));
  }
  cairo_stroke(cr);
  Font(cr, style.font * 0.9);
  for (const PlotBand& b : plot.bands) {
    const double x0 = std::clamp(f.X(b.t0), ax.x, ax.x + ax.width);
    const double x1 = std::clamp(f.X(b.t1), ax.x, ax.x + ax.width);
    SetColor(cr, b.color, b.alpha);
    cairo_rectangle(cr, x0, ax.y, x1 - x0, ax.height);
    cairo_fill(cr);
    if (!b.label.empty()) {
      // Beside the band at the bottom: right of it, or left when it would leave the axes.
      SetColor(cr, style.ink);
      const double pad = 0.3 * style.font, y = ax.y + ax.height - 0.5 * style.font;
      if (x1 + pad + TextWidth(cr, b.label) <= ax.x + ax.width)
        Text(cr, b.label, x1 + pad, y);
      else
        Text(cr, b.label, x0 - pad, y, 1);
    }
  }

  // Series, clipped to the axes; NaN breaks a line. Long records are thinned to the extremes of
  // each half pixel column, which draws the same picture.
  cairo_save(cr);
  cairo_rectangle(cr, ax.x, ax.y, ax.width, ax.height);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  const auto stroke = [&](const PlotSeries& s, const Eigen::Vector3f& color, bool dashed,
                          bool on_right) {
    CRASHREEL_ASSERT(s.t.size() == s.y.size());
    const auto y_of = [&](double v) { return on_right ? f.YRight(v) : f.Y(v); };
    SetColor(cr, color);
    cairo_set_line_width(cr, style.line_width);
    const double dashes[] = {4 * style.line_width, 2.5 * style.line_width};
    cairo_set_dash(cr, dashes, dashed ? 2 : 0, 0);
    const std::size_t columns = static_cast<std::size_t>(std::max(1.0, 2 * ax.width));
    const bool thin = s.t.size() > 4 * columns;
    bool pen = false;
    std::size_t k = 0;
    while (k < s.t.size()) {
      if (!std::isfinite(s.y[k])) {
        pen = false;
        ++k;
        continue;
      }
      if (!thin) {
        const double x = f.X(s.t[k]), y = y_of(s.y[k]);
        pen ? cairo_line_to(cr, x, y) : cairo_move_to(cr, x, y);
        pen = true;
        ++k;
        continue;
      }
      // The samples of this half column: first, min, max, last in time order.
      const double column = std::floor((f.X(s.t[k]) - ax.x) * 2);
      std::size_t lo = k, hi = k, end = k;
      while (end < s.t.size() && std::isfinite(s.y[end]) &&
             std::floor((f.X(s.t[end]) - ax.x) * 2) == column) {
        if (s.y[end] < s.y[lo]) lo = end;
        if (s.y[end] > s.y[hi]) hi = end;
        ++end;
      }
      const std::size_t order[] = {k, std::min(lo, hi), std::max(lo, hi), end - 1};
      for (std::size_t j : order) {
        const double x = f.X(s.t[j]), y = y_of(s.y[j]);
        pen ? cairo_line_to(cr, x, y) : cairo_move_to(cr, x, y);
        pen = true;
      }
      k = end;
    }
    cairo_stroke(cr);
  };
  // Every series in legend order: the left axis's, then the right's (dashed unless coloured).
  struct Drawn {
    const PlotSeries* series;
    Eigen::Vector3f color;
    bool dashed;
    bool right;
  };
  std::vector<Drawn> drawn;
  for (const PlotSeries& series : plot.series)
    drawn.push_back({&series, ColorOf(series, drawn.size()), series.dashed, false});
  for (const PlotSeries& series : plot.right_series)
    drawn.push_back(
        {&series, ColorOf(series, drawn.size()), series.dashed || !series.color.has_value(), true});
  for (const Drawn& d : drawn) stroke(*d.series, d.color, d.dashed, d.right);
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_restore(cr);

  // Axes box and tick labels.
  SetColor(cr, style.ink);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, crisp(ax.x), crisp(ax.y), std::round(ax.width), std::round(ax.height));
  cairo_stroke(cr);
  Font(cr, style.font);
  for (double t : f.t_ticks)
    Text(cr, TickText(t * plot.x_scale), f.X(t), ax.y + ax.height + 1.15 * style.font, 0.5);
  for (double v : f.y_ticks)
    Text(cr, TickText(v), ax.x - 0.35 * style.font, f.Y(v) + 0.35 * style.font, 1);
  for (double v : f.right_ticks)
    Text(cr, TickText(v), ax.x + ax.width + 0.35 * style.font, f.YRight(v) + 0.35 * style.font);
  if (!plot.x_label.empty())
    Text(cr, plot.x_label, ax.x + ax.width / 2, ax.y + ax.height + 2.35 * style.font, 0.5);
  if (!plot.y_label.empty()) {
    cairo_save(cr);
    cairo_move_to(cr, area.x + 1.05 * style.font, ax.y + ax.height / 2);
    cairo_rotate(cr, -std::acos(-1.0) / 2);
    cairo_rel_move_to(cr, -TextWidth(cr, plot.y_label) / 2, 0);
    cairo_show_text(cr, plot.y_label.c_str());
    cairo_restore(cr);
  }
  if (f.right && !plot.right_label.empty()) {
    cairo_save(cr);
    cairo_move_to(cr, area.x + area.width - 1.05 * style.font, ax.y + ax.height / 2);
    cairo_rotate(cr, std::acos(-1.0) / 2);
    cairo_rel_move_to(cr, -TextWidth(cr, plot.right_label) / 2, 0);
    cairo_show_text(cr, plot.right_label.c_str());
    cairo_restore(cr);
  }
  if (!plot.title.empty()) {
    Font(cr, style.font * 1.15, true);
    Text(cr, plot.title, ax.x, area.y + 1.2 * style.font);
  }

  // The notes' box (upper left) and the legend's (upper right), placed first so that event
  // labels keep clear of them.
  const double line = 1.25 * style.font;
  struct Box {
    double x = 0, y = 0, w = 0, h = 0;
    bool Overlaps(double x0, double x1, double y0, double y1) const {
      return w > 0 && x0 < x + w && x1 > x && y0 < y + h && y1 > y;
    }
  };
  Box notes, legend;
  Font(cr, style.font);
  if (!plot.notes.empty()) {
    double width = 0;
    for (const std::string& n : plot.notes) width = std::max(width, TextWidth(cr, n));
    notes = {ax.x + 2, ax.y + 2, width + 0.8 * style.font,
             line * static_cast<double>(plot.notes.size()) + 0.4 * style.font};
  }
  const bool has_legend = plot.legend && drawn.size() >= 2;
  const double swatch = 1.6 * style.font;
  Font(cr, style.font * 0.9);
  if (has_legend) {
    double width = 0;
    for (const Drawn& d : drawn) width = std::max(width, TextWidth(cr, d.series->label));
    const double w = width + swatch + 0.9 * style.font;
    legend = {ax.x + ax.width - w - 2, ax.y + 2, w,
              line * static_cast<double>(drawn.size()) + 0.3 * style.font};
  }

  // Event markers: a dashed line each, the label in the first row from the top where it
  // overlaps neither an earlier label nor the boxes.
  std::vector<const PlotMarker*> markers;
  for (const PlotMarker& m : plot.markers) markers.push_back(&m);
  std::stable_sort(markers.begin(), markers.end(),
                   [](const PlotMarker* a, const PlotMarker* b) { return a->t < b->t; });
  std::vector<double> row_end;  // right edge of the last label in each row
  for (const PlotMarker* m : markers) {
    if (m->t < f.t_min || m->t > f.t_max) continue;
    const double x = crisp(f.X(m->t));
    const double dashes[] = {3, 3};
    cairo_set_dash(cr, dashes, 2, 0);
    SetColor(cr, style.ink, 0.8);
    cairo_move_to(cr, x, ax.y);
    cairo_line_to(cr, x, ax.y + ax.height);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    if (m->label.empty()) continue;
    const double pad = 0.3 * style.font, w = TextWidth(cr, m->label);
    const bool right = x + pad + w > ax.x + ax.width;
    const double x0 = right ? x - pad - w : x + pad;
    const double row_height = 1.1 * style.font;
    std::size_t row = 0;
    const auto free = [&](std::size_t r) {
      const double top = ax.y + 0.15 * style.font + row_height * static_cast<double>(r);
      return (r >= row_end.size() || row_end[r] <= x0 - pad) &&
             !notes.Overlaps(x0, x0 + w, top, top + row_height) &&
             !legend.Overlaps(x0, x0 + w, top, top + row_height);
    };
    while (!free(row)) ++row;
    if (row >= row_end.size()) row_end.resize(row + 1, -1e300);
    row_end[row] = x0 + w;
    SetColor(cr, style.ink);
    Text(cr, m->label, x0, ax.y + (1.0 + 1.1 * static_cast<double>(row)) * style.font);
  }
  if (plot.cursor && *plot.cursor >= f.t_min && *plot.cursor <= f.t_max) {
    const double x = crisp(f.X(*plot.cursor));
    SetColor(cr, style.cursor);
    cairo_set_line_width(cr, 1);
    cairo_move_to(cr, x, ax.y + 1);
    cairo_line_to(cr, x, ax.y + ax.height - 1);
    cairo_stroke(cr);
  }

  // Notes and legend on a veil so lines under them stay readable.
  if (notes.w > 0) {
    Font(cr, style.font);
    SetColor(cr, style.background, 0.8);
    cairo_rectangle(cr, notes.x, notes.y, notes.w, notes.h);
    cairo_fill(cr);
    SetColor(cr, style.ink);
    for (std::size_t i = 0; i < plot.notes.size(); ++i)
      Text(cr, plot.notes[i], notes.x + 0.4 * style.font,
           notes.y + line * static_cast<double>(i + 1) - 0.1 * style.font);
  }
  if (has_legend) {
    Font(cr, style.font * 0.9);
    SetColor(cr, style.background, 0.85);
    cairo_rectangle(cr, legend.x, legend.y, legend.w, legend.h);
    cairo_fill(cr);
    for (std::size_t i = 0; i < drawn.size(); ++i) {
      const double y = legend.y + line * (static_cast<double>(i) + 0.5) + 0.15 * style.font;
      SetColor(cr, drawn[i].color);
      cairo_set_line_width(cr, style.line_width);
      const double dashes[] = {4 * style.line_width, 2.5 * style.line_width};
      cairo_set_dash(cr, dashes, drawn[i].dashed ? 2 : 0, 0);
      cairo_move_to(cr, legend.x + 0.3 * style.font, y);
      cairo_line_to(cr, legend.x + 0.3 * style.font + swatch - 0.4 * style.font, y);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
      SetColor(cr, style.ink);
      Text(cr, drawn[i].series->label, legend.x + 0.3 * style.font + swatch, y + 0.33 * style.font);
    }
  }
}

cairo_status_t Append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

Eigen::Vector3f PaletteColor(std::size_t index) { return kPalette[index % std::size(kPalette)]; }

std::vector<double> NiceTicks(double lo, double hi, int count) {
  CRASHREEL_ASSERT(count >= 1);
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double t = first; t <= hi + 1e-9 * step; t += step) ticks.push_back(t);
  return ticks;
}

PlotFrame LayoutPlot(const Plot& plot, const PlotArea& area, const PlotStyle& style) {
  PlotFrame f;
  Range t, y;
  for (const PlotSeries& s : plot.series) {
    for (double v : s.t) t.Add(v);
    for (double v : s.y) y.Add(v);
  }
  if (y.Empty()) y = {0, 1};
  for (const PlotSeries& s : plot.right_series)
    for (double v : s.t) t.Add(v);
  if (t.Empty()) t = {0, 1};
  f.t_min = plot.t_min.value_or(t.lo);
  f.t_max = plot.t_max.value_or(t.hi);
  if (!(f.t_max > f.t_min)) f.t_max = f.t_min + 1;
  NiceRange(y, plot.y_min, plot.y_max, &f.y_min, &f.y_max);
  f.y_ticks = NiceTicks(f.y_min, f.y_max, 5);
  f.right = !plot.right_series.empty();
  if (f.right) {
    Range r;
    for (const PlotSeries& s : plot.right_series)
      for (double v : s.y) r.Add(v);
    if (r.Empty()) r = {0, 1};
    NiceRange(r, plot.right_min, plot.right_max, &f.right_min, &f.right_max);
    f.right_ticks = NiceTicks(f.right_min, f.right_max, 5);
  }
  // Margins from the font: tick labels left (and right) and below, the title above.
  const auto margin = [&](const std::vector<double>& ticks, const std::string& label) {
    std::size_t label_chars = 1;
    for (double v : ticks) label_chars = std::max(label_chars, TickText(v).size());
    return (label.empty() ? 0.6 : 1.9) * style.font +
           0.62 * style.font * static_cast<double>(label_chars);
  };
  const double left = std::max(plot.min_left, margin(f.y_ticks, plot.y_label));
  const double top = (plot.title.empty() ? 0.8 : 1.9) * style.font;
  const double bottom = (plot.x_label.empty() ? 1.8 : 3.1) * style.font;
  const double right = std::max(
      plot.min_right, f.right ? margin(f.right_ticks, plot.right_label) : 0.9 * style.font);
  f.axes = {area.x + left, area.y + top, std::max(1.0, area.width - left - right),
            std::max(1.0, area.height - top - bottom)};
  const int t_count = std::max(2, static_cast<int>(f.axes.width / (5 * style.font)));
  f.t_ticks = NiceTicks(f.t_min, f.t_max, t_count);
  return f;
}

void AlignStacked(std::vector<Plot>* plots, const std::vector<PlotArea>& areas,
                  const PlotStyle& style) {
  CRASHREEL_ASSERT(plots->size() == areas.size());
  double left = 0, right = 0;
  for (std::size_t i = 0; i < plots->size(); ++i) {
    Plot& p = (*plots)[i];
    p.min_left = p.min_right = 0;
    const PlotFrame f = LayoutPlot(p, areas[i], style);
    left = std::max(left, f.axes.x - areas[i].x);
    right = std::max(right, areas[i].x + areas[i].width - (f.axes.x + f.axes.width));
  }
  for (Plot& p : *plots) {
    p.min_left = left;
    p.min_right = right;
  }
}

std::vector<PlotArea> StackAreas(const PlotArea& area, int n, double gap) {
  CRASHREEL_ASSERT(n >= 1);
  std::vector<PlotArea> out;
  const double h = (area.height - gap * (n - 1)) / n;
  for (int i = 0; i < n; ++i) out.push_back({area.x, area.y + i * (h + gap), area.width, h});
  return out;
}

void DrawPlot(const Plot& plot, const PlotArea& area, Image* image, const PlotStyle& style) {
  const int x0 = static_cast<int>(std::round(area.x)), y0 = static_cast<int>(std::round(area.y));
  const int w = std::min(static_cast<int>(std::round(area.width)), image->width - x0);
  const int h = std::min(static_cast<int>(std::round(area.height)), image->height - y0);
  if (w <= 0 || h <= 0 || x0 < 0 || y0 < 0) return;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t* cr = cairo_create(surface);
  cairo_translate(cr, -x0, -y0);
  Draw(cr, plot,
       {static_cast<double>(x0), static_cast<double>(y0), static_cast<double>(w),
        static_cast<double>(h)},
       style, true);
  cairo_destroy(cr);
  cairo_surface_flush(surface);
  // RGB24 is 0x00RRGGBB per native-endian 32-bit word.
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < h; ++y) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = image->Pixel(x0 + x, y0 + y);
      p[0] = static_cast<std::uint8_t>(row[x] >> 16);
      p[1] = static_cast<std::uint8_t>(row[x] >> 8);
      p[2] = static_cast<std::uint8_t>(row[x]);
      p[3] = 255;
    }
  }
  cairo_surface_destroy(surface);
}

PlotArea DrawArrowKey(double length, const std::string& label, const Eigen::Vector3f& color,
                      double right, double bottom, Image* image, const PlotStyle& style) {
  // Measured on a scratch surface first.
  cairo_surface_t* scratch = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1);
  cairo_t* measure = cairo_create(scratch);
  Font(measure, style.font);
  const double text = TextWidth(measure, label);
  cairo_destroy(measure);
  cairo_surface_destroy(scratch);
  const double pad = 0.6 * style.font, gap = 0.5 * style.font;
  const int w = static_cast<int>(std::ceil(pad + length + gap + text + pad));
  const int h = static_cast<int>(std::ceil(2.0 * style.font));
  const int x0 = static_cast<int>(std::round(right)) - w;
  const int y0 = static_cast<int>(std::round(bottom)) - h;
  const PlotArea box{static_cast<double>(x0), static_cast<double>(y0), static_cast<double>(w),
                     static_cast<double>(h)};
  if (x0 < 0 || y0 < 0 || x0 + w > image->width || y0 + h > image->height) return box;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t* cr = cairo_create(surface);
  SetColor(cr, style.background);
  cairo_paint(cr);
  const double y = 0.5 * h, x1 = pad, x2 = pad + length;
  const double barb = 0.25 * length, c = 0.906307787, sn = 0.422618262;  // 25 degrees
  SetColor(cr, color);
  cairo_set_line_width(cr, 1.5 * style.line_width);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_move_to(cr, x1, y);
  cairo_line_to(cr, x2, y);
  cairo_move_to(cr, x2 - barb * c, y - barb * sn);
  cairo_line_to(cr, x2, y);
  cairo_line_to(cr, x2 - barb * c, y + barb * sn);
  cairo_stroke(cr);
  SetColor(cr, style.ink);
  Font(cr, style.font);
  Text(cr, label, x2 + gap, y + 0.35 * style.font);
  cairo_destroy(cr);
  cairo_surface_flush(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int yy = 0; yy < h; ++yy) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(yy) * stride);
    for (int xx = 0; xx < w; ++xx) {
      std::uint8_t* p = image->Pixel(x0 + xx, y0 + yy);
      p[0] = static_cast<std::uint8_t>(row[xx] >> 16);
      p[1] = static_cast<std::uint8_t>(row[xx] >> 8);
      p[2] = static_cast<std::uint8_t>(row[xx]);
      p[3] = 255;
    }
  }
  cairo_surface_destroy(surface);
  return box;
}

std::string PlotDocument(const std::vector<Plot>& plots, double width, double height,
                         PlotFormat format, const PlotStyle& style) {
  CRASHREEL_ASSERT(!plots.empty() && width > 0 && height > 0);
  std::string bytes;
  cairo_surface_t* surface = nullptr;
  switch (format) {
    case PlotFormat::kPng:
      surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(std::round(width)),
                                           static_cast<int>(std::round(height)));
      break;
    case PlotFormat::kSvg:
      surface = cairo_svg_surface_create_for_stream(Append, &bytes, width, height);
      break;
    case PlotFormat::kPdf:
      surface = cairo_pdf_surface_create_for_stream(Append, &bytes, width, height);
      break;
  }
  cairo_t* cr = cairo_create(surface);
  const double gap = style.font * 0.8;
  const std::vector<PlotArea> areas =
      StackAreas({0, 0, width, height}, static_cast<int>(plots.size()), gap);
  SetColor(cr, style.background);
  cairo_paint(cr);
  for (std::size_t i = 0; i < plots.size(); ++i)
    Draw(cr, plots[i], areas[i], style, format == PlotFormat::kPng);
  cairo_destroy(cr);
  if (format == PlotFormat::kPng) cairo_surface_write_to_png_stream(surface, Append, &bytes);
  cairo_surface_finish(surface);
  const cairo_status_t status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  CRASHREEL_ASSERT(status == CAIRO_STATUS_SUCCESS);
  return bytes;
}

}  // namespace crashreel::render
