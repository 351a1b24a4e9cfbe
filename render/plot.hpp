#pragma once
/// @file
/// Time-history plots, GL-free: a plot description (series, shaded intervals such as the HIC
/// window, event markers, a cursor at the frame's time, notes), laid out into a rectangle and
/// drawn with Cairo (anti-aliased lines and text) onto an RGBA image, or written as a PNG, SVG
/// or PDF document. The movie's plot panel and `crashreel plot` both use it. Cairo stays inside
/// render/plot.cpp.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "sim/kinematics/mesh.hpp"

namespace crashreel::render {

struct PlotSeries {
  std::string label;                     ///< legend text ("head resultant", "run B")
  std::vector<double> t;                 ///< s
  std::vector<double> y;                 ///< in the plot's unit
  std::optional<Eigen::Vector3f> color;  ///< default: the palette by series index
  bool dashed = false;
};

/// A shaded time interval (the HIC window), labelled inside the plot.
struct PlotBand {
  double t0 = 0, t1 = 0;
  std::string label;
  Eigen::Vector3f color{0.98f, 0.78f, 0.35f};
  double alpha = 0.45;
};

/// A vertical line at an event (head strike), labelled at its top.
struct PlotMarker {
  double t = 0;
  std::string label;
};

struct Plot {
  std::string title;    ///< above the axes ("head acceleration")
  std::string y_label;  ///< with its unit ("resultant (g)")
  std::string x_label = "time (ms)";
  double x_scale = 1000;  ///< the x axis shows t * x_scale (ms by default)
  std::vector<PlotSeries> series;
  std::vector<PlotBand> bands;
  std::vector<PlotMarker> markers;
  std::optional<double> cursor;                      ///< s: the frame's time
  std::optional<double> t_min, t_max, y_min, y_max;  ///< default: from the data
  std::vector<std::string> notes;  ///< lines in the upper left ("HIC36 780 (118-135 ms)")
  bool legend = true;              ///< when there are two or more series
  /// Series on a second y axis at the right (two figures of different units against one
  /// parameter, as in the seed report's figures 15-19), with its own label and range. Drawn
  /// dashed unless they name a colour, and listed after `series` in the legend.
  std::vector<PlotSeries> right_series;
  std::string right_label;
  std::optional<double> right_min, right_max;
  /// px: the axes start at least this far in from the area's left and right edges, so that
  /// stacked plots share their time axis's pixels (AlignStacked sets them).
  double min_left = 0, min_right = 0;
};

/// Sizes and colours, in the output's units (pixels for images, points for SVG and PDF).
struct PlotStyle {
  double font = 12;         ///< tick labels; titles 1.15x
  double line_width = 1.5;  ///< series
  Eigen::Vector3f background{1, 1, 1};
  Eigen::Vector3f ink{0.12f, 0.12f, 0.14f};  ///< axes and text
  Eigen::Vector3f grid{0.88f, 0.88f, 0.90f};
  /// Whole 255ths, which Cairo's 8-bit surfaces hold exactly.
  Eigen::Vector3f cursor{217 / 255.0f, 26 / 255.0f, 26 / 255.0f};
};

struct PlotArea {
  double x = 0, y = 0, width = 0, height = 0;  ///< top-left origin, y down
};

/// Where the data go in an area: the axes' rectangle and the data ranges (after nice rounding).
struct PlotFrame {
  PlotArea axes;
  double t_min = 0, t_max = 1, y_min = 0, y_max = 1;
  std::vector<double> t_ticks, y_ticks;  ///< in data units (s, plot unit)
  bool right = false;                    ///< a right axis (Plot::right_series)
  double right_min = 0, right_max = 1;
  std::vector<double> right_ticks;
  double X(double t) const { return axes.x + (t - t_min) / (t_max - t_min) * axes.width; }
  double Y(double v) const {
    return axes.y + axes.height - (v - y_min) / (y_max - y_min) * axes.height;
  }
  double YRight(double v) const {
    return axes.y + axes.height - (v - right_min) / (right_max - right_min) * axes.height;
  }
};

/// The layout DrawPlot uses (for tests and for placing things over a plot).
PlotFrame LayoutPlot(const Plot& plot, const PlotArea& area, const PlotStyle& style = {});

/// Plots stacked in `areas` (one each, equally wide) given the widest plot's margins, so that
/// their axes line up and one time falls on the same pixel column in each (a panel's cursor).
void AlignStacked(std::vector<Plot>* plots, const std::vector<PlotArea>& areas,
                  const PlotStyle& style);

/// Draws the plot into `area` of `image` (opaque: the area is filled with the background).
/// The cursor is a one-pixel line in the pixel column floor(frame.X(cursor)).
void DrawPlot(const Plot& plot, const PlotArea& area, Image* image, const PlotStyle& style = {});

/// `area` split into `n` plots stacked from top to bottom with `gap` between them.
std::vector<PlotArea> StackAreas(const PlotArea& area, int n, double gap);

/// The legend of force arrows: a horizontal arrow `length` pixels long in `color` (its head a
/// quarter of it, as the view draws arrows) and `label` after it ("1000 lbf"), in an opaque
/// box of the background colour whose bottom-right corner is (right, bottom). Returns the box.
PlotArea DrawArrowKey(double length, const std::string& label, const Eigen::Vector3f& color,
                      double right, double bottom, Image* image, const PlotStyle& style = {});

enum class PlotFormat { kPng, kSvg, kPdf };
/// The plots stacked in one document of width x height (pixels for PNG, points for SVG and
/// PDF), as the file's bytes.
std::string PlotDocument(const std::vector<Plot>& plots, double width, double height,
                         PlotFormat format, const PlotStyle& style = {});

/// The colour series `index` gets when it names none.
Eigen::Vector3f PaletteColor(std::size_t index);

/// "Nice" tick values (1, 2, 5 x 10^k steps) covering [lo, hi] with about `count` ticks.
std::vector<double> NiceTicks(double lo, double hi, int count);

}  // namespace crashreel::render
