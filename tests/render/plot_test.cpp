#include "render/plot.hpp"

#include <expat.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "io/png.hpp"
#include "tests/image_support.hpp"
#include "tests/test_support.hpp"

namespace crashreel::render {
namespace {

using ::testing::ElementsAre;

// A 10 ms half-sine of 80 g sampled at 0.1 ms, from 0 to 40 ms.
Plot HeadPlot() {
  Plot p;
  p.title = "head acceleration";
  p.y_label = "resultant (g)";
  PlotSeries s;
  s.label = "simulation";
  for (int k = 0; k <= 400; ++k) {
    const double t = k * 1e-4;
    s.t.push_back(t);
    s.y.push_back(t > 0.01 && t < 0.02 ? 80 * std::sin(std::acos(-1.0) * (t - 0.01) / 0.01) : 0);
  }
  p.series.push_back(s);
  p.bands.push_back({0.0117, 0.0183, "HIC36 237"});
  p.markers.push_back({0.01, "head strike"});
  return p;
}

TEST(Plot, NiceTicks) {
  EXPECT_THAT(NiceTicks(0, 1, 5), ElementsAre(0, 0.2, 0.4, 0.6000000000000001, 0.8, 1));
  EXPECT_THAT(NiceTicks(-3, 17, 4), ElementsAre(0, 5, 10, 15));
  EXPECT_THAT(NiceTicks(0, 0.2, 4), ElementsAre(0, 0.05, 0.1, 0.15000000000000002, 0.2));
  const auto many = NiceTicks(12.3, 9876, 6);
  EXPECT_EQ(many.front(), 2000);
  EXPECT_EQ(many.back(), 8000);
}

TEST(Plot, LayoutCoversTheDataOutToNiceTicks) {
  const PlotFrame f = LayoutPlot(HeadPlot(), {0, 0, 600, 300});
  EXPECT_DOUBLE_EQ(f.t_min, 0);
  EXPECT_DOUBLE_EQ(f.t_max, 0.04);
  EXPECT_LE(f.y_min, 0);
  EXPECT_GE(f.y_max, 80);
  EXPECT_LT(f.y_max, 101);
  EXPECT_DOUBLE_EQ(f.Y(f.y_min), f.axes.y + f.axes.height);
  EXPECT_DOUBLE_EQ(f.X(0.02), f.axes.x + f.axes.width / 2);
  // The axes lie inside the area with room for labels.
  EXPECT_GT(f.axes.x, 20);
  EXPECT_LT(f.axes.x + f.axes.width, 600);
  EXPECT_GT(f.axes.y, 10);
  EXPECT_LT(f.axes.y + f.axes.height, 300 - 20);
}

TEST(Plot, CursorSitsInThePixelColumnOfTheFramesTime) {
  const PlotStyle style;
  const std::uint8_t r = static_cast<std::uint8_t>(std::lround(style.cursor.x() * 255));
  const std::uint8_t g = static_cast<std::uint8_t>(std::lround(style.cursor.y() * 255));
  const std::uint8_t b = static_cast<std::uint8_t>(std::lround(style.cursor.z() * 255));
  for (double t : {0.005, 0.0123, 0.0301}) {
    Plot p = HeadPlot();
    p.bands.clear();
    p.markers.clear();
    p.cursor = t;
    Image image(640, 360);
    const PlotArea area{20, 30, 600, 300};
    DrawPlot(p, area, &image);
    const PlotFrame f = LayoutPlot(p, area);
    const int column = static_cast<int>(std::floor(f.X(t)));
    // Down the cursor, away from the curve: the cursor colour exactly, and not beside it.
    int hits = 0, beside = 0;
    for (int y = static_cast<int>(f.axes.y) + 4; y < static_cast<int>(f.axes.y + f.axes.height) - 4;
         ++y) {
      const std::uint8_t* p0 = image.Pixel(column, y);
      hits += p0[0] == r && p0[1] == g && p0[2] == b;
      for (int dx : {-2, 2}) {
        const std::uint8_t* q = image.Pixel(column + dx, y);
        beside += q[0] == r && q[1] == g && q[2] == b;
      }
    }
    const std::uint8_t* mid = image.Pixel(column, static_cast<int>(f.axes.y + f.axes.height / 3));
    EXPECT_GT(hits, 0.8 * (f.axes.height - 8))
        << t << ": column " << column << " holds " << int(mid[0]) << "," << int(mid[1]) << ","
        << int(mid[2]);
    EXPECT_EQ(beside, 0) << t;
  }
}

TEST(Plot, DrawsTheCurveWhereTheLayoutSays) {
  Image image(640, 360);
  const PlotArea area{0, 0, 640, 360};
  Plot p = HeadPlot();
  p.bands.clear();
  p.markers.clear();
  DrawPlot(p, area, &image);
  WritePng(std::string(CRASHREEL_TEST_OUTPUT_DIR) + "/plot_head.png", image);
  const PlotFrame f = LayoutPlot(p, area);
  // At the peak (15 ms, 80 g) the series colour is within a pixel or two.
  const int x = static_cast<int>(f.X(0.015)), y = static_cast<int>(f.Y(80));
  bool found = false;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const std::uint8_t* q = image.Pixel(x + dx, y + dy);
      found = found || (q[2] > 120 && q[0] < 90);  // the palette's first colour, blue
    }
  EXPECT_TRUE(found);
  // Nowhere above the peak is blue.
  for (int yy = static_cast<int>(f.axes.y) + 1; yy < y - 4; ++yy) {
    const std::uint8_t* q = image.Pixel(x, yy);
    EXPECT_FALSE(q[2] > 120 && q[0] < 90) << yy;
  }
}

// A right axis: its own range out to nice ticks, independent of the left one, and its series
// drawn against it (a line from (0, 0.2) to (1, 0.6) on a right axis while the left holds 0-300).
TEST(Plot, RightAxisHasItsOwnRangeAndItsSeriesFollowsIt) {
  Plot p;
  p.x_scale = 1;
  p.y_label = "HIC";
  p.right_label = "deflection (in)";
  p.series.push_back({"HIC", {0, 1}, {0, 300}, Eigen::Vector3f(0, 0, 1), false});
  p.right_series.push_back({"deflection", {0, 1}, {0.2, 0.6}, Eigen::Vector3f(1, 0, 0), false});
  const PlotArea area{0, 0, 640, 360};
  const PlotFrame f = LayoutPlot(p, area);
  ASSERT_TRUE(f.right);
  EXPECT_GE(f.y_max, 300);
  EXPECT_LE(f.right_min, 0.2);
  EXPECT_GE(f.right_max, 0.6);
  EXPECT_LT(f.right_max, 1);  // nice ticks around the right data, not the left's 0-300
  EXPECT_FALSE(f.right_ticks.empty());
  // Room for the right axis's labels: the axes end well inside the area.
  Plot left_only;
  left_only.x_scale = 1;
  left_only.y_label = p.y_label;
  left_only.series = p.series;
  const PlotFrame alone = LayoutPlot(left_only, area);
  EXPECT_LT(f.axes.x + f.axes.width, alone.axes.x + alone.axes.width - 20);
  Image image(640, 360);
  DrawPlot(p, area, &image);
  WritePng(std::string(CRASHREEL_TEST_OUTPUT_DIR) + "/plot_right_axis.png", image);
  // Half way along, the red series is where the right axis puts 0.4 (within two pixels), and
  // not where the left axis would put 0.4 (the bottom row).
  const int x = static_cast<int>(f.X(0.5)), y = static_cast<int>(f.YRight(0.4));
  bool red = false;
  for (int dy = -2; dy <= 2; ++dy) {
    const std::uint8_t* q = image.Pixel(x, y + dy);
    red = red || (q[0] > 180 && q[1] < 120 && q[2] < 120);
  }
  EXPECT_TRUE(red) << "at " << x << "," << y;
}

// Expat parses the SVG: it is well-formed XML with an <svg> root of the requested size.
struct SvgCheck {
  std::string root;
  std::string width, height;
  int elements = 0;
};

// A panel's plots share their time axis: a load in thousands of pounds (tick labels of four
// characters) above a deformation in tens of thousandths of an inch (six) start and end their
// axes on the same pixels once aligned, so a cursor at t stands in the same column in both.
TEST(Plot, StackedPlotsAlignedShareTheirTimeAxis) {
  Plot load = HeadPlot(), small = HeadPlot();
  for (double& v : load.series[0].y) v *= 25;     // up to 2000
  for (double& v : small.series[0].y) v *= 3e-5;  // up to 0.0024
  const std::vector<PlotArea> areas = StackAreas({0, 0, 400, 400}, 2, 8);
  const PlotFrame a0 = LayoutPlot(load, areas[0]), b0 = LayoutPlot(small, areas[1]);
  ASSERT_GT(b0.axes.x, a0.axes.x + 1) << "the wider tick labels need the wider margin";
  std::vector<Plot> plots{load, small};
  AlignStacked(&plots, areas, PlotStyle{});
  const PlotFrame a = LayoutPlot(plots[0], areas[0]), b = LayoutPlot(plots[1], areas[1]);
  EXPECT_DOUBLE_EQ(a.axes.x, b0.axes.x);  // the widest margin is kept
  EXPECT_DOUBLE_EQ(b.axes.x, a.axes.x);
  EXPECT_DOUBLE_EQ(b.axes.width, a.axes.width);
  EXPECT_DOUBLE_EQ(a.X(0.015), b.X(0.015));
}

TEST(Plot, SvgIsWellFormedXml) {
  const std::string svg = PlotDocument({HeadPlot(), HeadPlot()}, 480, 360, PlotFormat::kSvg);
  SvgCheck check;
  XML_Parser parser = XML_ParserCreate(nullptr);
  XML_SetUserData(parser, &check);
  XML_SetStartElementHandler(parser, [](void* data, const XML_Char* name, const XML_Char** atts) {
    auto* c = static_cast<SvgCheck*>(data);
    if (c->elements++ == 0) {
      c->root = name;
      for (int i = 0; atts[i]; i += 2) {
        if (std::string(atts[i]) == "width") c->width = atts[i + 1];
        if (std::string(atts[i]) == "height") c->height = atts[i + 1];
      }
    }
  });
  const XML_Status status = XML_Parse(parser, svg.data(), static_cast<int>(svg.size()), XML_TRUE);
  EXPECT_EQ(status, XML_STATUS_OK) << XML_ErrorString(XML_GetErrorCode(parser)) << " at line "
                                   << XML_GetCurrentLineNumber(parser);
  XML_ParserFree(parser);
  EXPECT_EQ(check.root, "svg");
  EXPECT_EQ(check.width, "480pt");
  EXPECT_EQ(check.height, "360pt");
  EXPECT_GT(check.elements, 20);
}

// The PDF's cross-reference table points at its objects: every in-use entry's byte offset
// starts "N 0 obj" for its own N, and startxref points at the table.
TEST(Plot, PdfCrossReferencesPointAtTheirObjects) {
  const std::string pdf = PlotDocument({HeadPlot()}, 480, 360, PlotFormat::kPdf);
  ASSERT_EQ(pdf.rfind("%PDF-", 0), 0u);
  ASSERT_NE(pdf.find("%%EOF"), std::string::npos);
  const auto startxref = pdf.rfind("startxref");
  ASSERT_NE(startxref, std::string::npos);
  const std::size_t xref = std::stoul(pdf.substr(startxref + 9));
  ASSERT_EQ(pdf.compare(xref, 4, "xref"), 0);
  std::istringstream table(pdf.substr(xref + 4));
  int first = 0, count = 0;
  table >> first >> count;
  ASSERT_GT(count, 3);
  int checked = 0;
  for (int i = 0; i < count; ++i) {
    std::string offset, generation, kind;
    table >> offset >> generation >> kind;
    if (kind != "n") continue;
    const std::string expected = std::to_string(first + i) + " 0 obj";
    EXPECT_EQ(pdf.compare(std::stoul(offset), expected.size(), expected), 0) << expected;
    ++checked;
  }
  EXPECT_EQ(checked, count - 1);  // all but the free head of the list
}

TEST(Plot, PngDocumentDecodes) {
  const std::string png = PlotDocument({HeadPlot()}, 400, 250, PlotFormat::kPng);
  const std::string path = std::string(CRASHREEL_TEST_OUTPUT_DIR) + "/plot_document.png";
  std::ofstream(path, std::ios::binary) << png;
  const Image image = ReadPng(path);
  EXPECT_EQ(image.width, 400);
  EXPECT_EQ(image.height, 250);
}

}  // namespace
}  // namespace crashreel::render
