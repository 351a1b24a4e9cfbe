#include "render/edge_aa.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

namespace crashreel::render {
namespace {

constexpr std::uint8_t kInk = 200, kPaper = 40;

// An image of ink where `inside(px, py)` holds at the pixel centre (aliased, as a rasteriser
// draws it), paper elsewhere.
Image Aliased(int w, int h, const std::function<bool(double, double)>& inside) {
  Image image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = image.Pixel(x, y);
      const std::uint8_t v = inside(x + 0.5, y + 0.5) ? kInk : kPaper;
      p[0] = p[1] = p[2] = v;
      p[3] = 255;
    }
  return image;
}

// What 2x2 supersampling makes of it: the mean of four samples at the quarter points.
Image Supersampled(int w, int h, const std::function<bool(double, double)>& inside) {
  Image image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int n = 0;
      for (double dy : {0.25, 0.75})
        for (double dx : {0.25, 0.75}) n += inside(x + dx, y + dy);
      std::uint8_t* p = image.Pixel(x, y);
      p[0] = p[1] = p[2] = static_cast<std::uint8_t>((n * kInk + (4 - n) * kPaper + 2) / 4);
      p[3] = 255;
    }
  return image;
}

// The fraction of each pixel where `inside` holds, by 32 x 32 samples.
std::vector<double> Coverage(int w, int h, const std::function<bool(double, double)>& inside) {
  std::vector<double> c(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int n = 0;
      for (int j = 0; j < 32; ++j)
        for (int i = 0; i < 32; ++i) n += inside(x + (i + 0.5) / 32, y + (j + 0.5) / 32);
      c[static_cast<std::size_t>(y) * w + x] = n / 1024.0;
    }
  return c;
}

struct Error {
  double mean = 0, max = 0;
  int pixels = 0;
};

// How far the grey levels are from the true coverage, in units of the ink-paper step, over
// the pixels the edge passes through and any other pixel that is not plain ink or paper.
Error CoverageError(const Image& image, const std::vector<double>& coverage) {
  Error e;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const double c = coverage[static_cast<std::size_t>(y) * image.width + x];
      const int level = image.Pixel(x, y)[0];
      const double v = (level - kPaper) / double(kInk - kPaper);
      if (c == 0 && level == kPaper) continue;
      if (c == 1 && level == kInk) continue;
      e.mean += std::abs(v - c);
      e.max = std::max(e.max, std::abs(v - c));
      ++e.pixels;
    }
  e.mean /= std::max(1, e.pixels);
  return e;
}

TEST(EdgeSmoother, FlatAndAxisAlignedImagesAreUnchanged) {
  // Straight horizontal and vertical edges and right-angled corners are already exact: no
  // staircase, nothing to smooth.
  const auto box = [](double x, double y) { return x > 10 && x < 30 && y > 5 && y < 17; };
  Image image = Aliased(40, 24, box);
  const Image before = image;
  EdgeSmoother smoother;
  smoother.Apply(&image);
  EXPECT_EQ(image.rgba, before.rgba);
  EXPECT_EQ(smoother.changed_pixels(), 0u);

  Image flat = Aliased(13, 7, [](double, double) { return false; });
  const Image flat_before = flat;
  smoother.Apply(&flat);  // another size: scratch follows
  EXPECT_EQ(flat.rgba, flat_before.rgba);
}

TEST(EdgeSmoother, ShallowEdgeGetsItsCoverage) {
  // A line of slope 0.2 (runs of five pixels): the staircase's grey levels become the area
  // each pixel has below the line.
  const auto below = [](double x, double y) { return y > 9.3 + 0.2 * x; };
  Image image = Aliased(64, 32, below);
  const std::vector<double> coverage = Coverage(64, 32, below);
  const Error aliased = CoverageError(image, coverage);
  EdgeSmoother smoother;
  smoother.Apply(&image);
  const Error smoothed = CoverageError(image, coverage);
  EXPECT_GT(aliased.mean, 0.2);  // the aliased staircase is off by a quarter on average
  EXPECT_LT(smoothed.mean, 0.06) << smoothed.max;
  EXPECT_LT(smoothed.max, 0.3);
  EXPECT_GT(smoother.changed_pixels(), 40u);
}

TEST(EdgeSmoother, SteepEdgeGetsItsCoverage) {
  // The same transposed (slope 5 in x): the column pass.
  const auto right = [](double x, double y) { return x > 9.3 + 0.2 * y; };
  Image image = Aliased(32, 64, right);
  const std::vector<double> coverage = Coverage(32, 64, right);
  const Error aliased = CoverageError(image, coverage);
  EdgeSmoother smoother;
  smoother.Apply(&image);
  const Error smoothed = CoverageError(image, coverage);
  EXPECT_GT(aliased.mean, 0.2);
  EXPECT_LT(smoothed.mean, 0.06);
  EXPECT_LT(smoothed.max, 0.3);
}

TEST(EdgeSmoother, TiltedDiskComesCloserToItsCoverage) {
  // Every slope at once, both passes. At the disk's top, bottom and sides (the curve's
  // extremes) a run's staircase cannot tell where the flat top lies within the pixel, so
  // MLAA errs there where supersampling does not; measured: aliased 0.199, smoothed 0.104,
  // 2x2 supersampled 0.074 of the ink step on average over the edge's pixels.
  const auto disk = [](double x, double y) {
    const double dx = (x - 40.2) / 30, dy = (y - 31.7) / 21;
    return dx * dx + dy * dy < 1;
  };
  Image image = Aliased(80, 64, disk);
  const std::vector<double> coverage = Coverage(80, 64, disk);
  const Error aliased = CoverageError(image, coverage);
  EdgeSmoother smoother;
  smoother.Apply(&image);
  const Error smoothed = CoverageError(image, coverage);
  const Error ss = CoverageError(Supersampled(80, 64, disk), coverage);
  EXPECT_LT(smoothed.mean, 0.6 * aliased.mean) << aliased.mean << " -> " << smoothed.mean;
  EXPECT_LT(smoothed.mean, 1.5 * ss.mean) << smoothed.mean << " vs 2x2 " << ss.mean;
}

TEST(EdgeSmoother, WeakStepsAreShadingNotEdges) {
  // Neighbours differing by less than the threshold (smooth shading) are left alone.
  Image image(40, 20);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x) {
      std::uint8_t* p = image.Pixel(x, y);
      const int v = 100 + (y > 8 + x / 5 ? EdgeSmoother::kDefaultThreshold - 1 : 0);
      p[0] = p[1] = p[2] = static_cast<std::uint8_t>(v);
      p[3] = 255;
    }
  const Image before = image;
  EdgeSmoother smoother;
  smoother.Apply(&image);
  EXPECT_EQ(image.rgba, before.rgba);
}

TEST(EdgeSmoother, ProtectedPixelsAreLeftAloneAndMadeOpaque) {
  // A shallow edge with a band of "line" pixels (alpha 0) across it: the band keeps its colour,
  // no pixel takes colour from it, and it comes out opaque.
  const auto below = [](double x, double y) { return y > 9.3 + 0.2 * x; };
  Image image = Aliased(64, 32, below);
  for (int y = 0; y < 32; ++y)
    for (int x = 30; x < 33; ++x) {
      std::uint8_t* p = image.Pixel(x, y);
      p[0] = 255, p[1] = 0, p[2] = 0, p[3] = 0;
    }
  EdgeSmoother smoother;
  smoother.Apply(&image);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      const std::uint8_t* p = image.Pixel(x, y);
      EXPECT_EQ(p[3], 255);
      if (x >= 30 && x < 33) {
        EXPECT_TRUE(p[0] == 255 && p[1] == 0 && p[2] == 0) << x << "," << y;
      } else {
        // Grey stays grey: nothing red was blended in.
        EXPECT_TRUE(p[0] == p[1] && p[1] == p[2]) << x << "," << y;
      }
    }
  // The edge on either side of the band is still smoothed.
  EXPECT_GT(smoother.changed_pixels(), 30u);
}

// The edges found eight pixels at a time (AVX2, where the processor has it) are those found
// four at a time: the same picture from a frame of shaded steps, lines' protected pixels and
// widths that leave the vector loops a remainder.
TEST(EdgeSmoother, WidestVectorsGiveTheSamePicture) {
  for (int w : {37, 64, 101}) {
    Image image(w, 29);
    std::uint32_t seed = 12345u + static_cast<std::uint32_t>(w);
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < w; ++x) {
        seed = seed * 1664525u + 1013904223u;
        std::uint8_t* p = image.Pixel(x, y);
        // Two tilted bands of ink over paper, shading noise of a few levels, and a
        // protected (alpha < 255) pixel now and then.
        const bool ink = (x + 2 * y) % 23 < 9 || (3 * x - y + 200) % 31 < 5;
        for (int c = 0; c < 3; ++c)
          p[c] = static_cast<std::uint8_t>((ink ? kInk - 20 * c : kPaper + 10 * c) + (seed >> 29));
        p[3] = (seed >> 24) % 41 == 0 ? 128 : 255;
      }
    Image wide = image, narrow = image;
    EdgeSmoother widest, baseline(EdgeSmoother::kDefaultThreshold, false);
    widest.Apply(&wide);
    baseline.Apply(&narrow);
    EXPECT_GT(widest.changed_pixels(), 20u) << w;
    EXPECT_EQ(widest.changed_pixels(), baseline.changed_pixels()) << w;
    EXPECT_EQ(wide.rgba, narrow.rgba) << w;
  }
}

}  // namespace
}  // namespace crashreel::render
