#include "io/internal/yuv420.hpp"

#include <gtest/gtest.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace crashreel::internal {
namespace {

struct Planes {
  Planes(int w, int h)
      : width(w),
        height(h),
        y(static_cast<std::size_t>(w * h)),
        u(static_cast<std::size_t>(w * h / 4)),
        v(static_cast<std::size_t>(w * h / 4)) {}
  Yuv420Planes View() { return {y.data(), width, u.data(), width / 2, v.data(), width / 2}; }
  int width, height;
  std::vector<std::uint8_t> y, u, v;
};

Planes Convert(const std::vector<std::uint8_t>& rgba, int w, int h, bool vectors) {
  Planes out(w, h);
  RgbaToYuv420Bt709(rgba.data(), w, h, out.View(), vectors);
  return out;
}

// The reference: swscale with the encoder's flags and siting (io/video_libav.cpp). swscale may
// write a little past small planes, hence the slack.
Planes Swscale(const std::vector<std::uint8_t>& rgba, int w, int h) {
  struct Free {
    void operator()(SwsContext* c) const { sws_freeContext(c); }
  };
  std::unique_ptr<SwsContext, Free> sws(sws_alloc_context());
  SwsContext* c = sws.get();
  av_opt_set_int(c, "srcw", w, 0);
  av_opt_set_int(c, "srch", h, 0);
  av_opt_set_int(c, "dstw", w, 0);
  av_opt_set_int(c, "dsth", h, 0);
  av_opt_set_int(c, "src_format", AV_PIX_FMT_RGBA, 0);
  av_opt_set_int(c, "dst_format", AV_PIX_FMT_YUV420P, 0);
  av_opt_set_int(c, "sws_flags", SWS_BICUBIC | SWS_FULL_CHR_H_INP | SWS_ACCURATE_RND, 0);
  int x = 0, y = 0;
  avcodec_enum_to_chroma_pos(&x, &y, AVCHROMA_LOC_LEFT);
  av_opt_set_int(c, "dst_h_chr_pos", x, 0);
  av_opt_set_int(c, "dst_v_chr_pos", y, 0);
  EXPECT_GE(sws_init_context(c, nullptr, nullptr), 0);
  const int* coefficients = sws_getCoefficients(AVCOL_SPC_BT709);
  sws_setColorspaceDetails(c, coefficients, 1, coefficients, 0, 0, 1 << 16, 1 << 16);
  Planes out(w, h);
  std::vector<std::uint8_t> y_pad(out.y.size() + 4096), u_pad(out.u.size() + 4096),
      v_pad(out.v.size() + 4096);
  const std::uint8_t* source[] = {rgba.data()};
  const int source_stride[] = {4 * w};
  std::uint8_t* destination[] = {y_pad.data(), u_pad.data(), v_pad.data()};
  const int destination_stride[] = {w, w / 2, w / 2};
  sws_scale(c, source, source_stride, 0, h, destination, destination_stride);
  std::copy_n(y_pad.begin(), out.y.size(), out.y.begin());
  std::copy_n(u_pad.begin(), out.u.size(), out.u.begin());
  std::copy_n(v_pad.begin(), out.v.size(), out.v.begin());
  return out;
}

int MaxDifference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  int worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

std::vector<std::uint8_t> Random(int w, int h, unsigned seed) {
  std::mt19937 g(seed);
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(4 * w * h));
  for (auto& b : rgba) b = static_cast<std::uint8_t>(g() & 255);
  return rgba;
}

// Rendered-like: a shaded backdrop, flat boxes with hard edges on odd and even columns and
// rows, one-pixel lines of saturated colour.
std::vector<std::uint8_t> RenderedLike(int w, int h) {
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(4 * w * h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &rgba[static_cast<std::size_t>(4 * (y * w + x))];
      p[0] = static_cast<std::uint8_t>(40 + 80 * y / h);
      p[1] = static_cast<std::uint8_t>(50 + 60 * x / w);
      p[2] = static_cast<std::uint8_t>(70 + 50 * y / h);
      p[3] = 255;
      if (x > w / 5 && x < w / 2 + 1 && y > h / 4 && y < 3 * h / 4)
        p[0] = 230, p[1] = 120, p[2] = 40;
      if (x % 37 == 5 || y % 29 == 3) p[0] = 255, p[1] = 0, p[2] = 0;
    }
  return rgba;
}

TEST(RgbaToYuv420, VectorCodeGivesTheBytesOfThePortableCode) {
  if (!Yuv420VectorsAvailable()) GTEST_SKIP() << "this processor has no AVX2";
  for (const auto& [w, h] : {std::pair{1280, 720}, {34, 14}, {18, 2}, {2, 2}, {66, 36}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    for (const auto& rgba : {Random(w, h, 7), RenderedLike(w, h)}) {
      const Planes a = Convert(rgba, w, h, true), b = Convert(rgba, w, h, false);
      EXPECT_EQ(a.y, b.y);
      EXPECT_EQ(a.u, b.u);
      EXPECT_EQ(a.v, b.v);
    }
  }
}

// swscale is the independent computation: same matrix, range, siting and filter, within one
// level everywhere (its fixed point rounds differently).
TEST(RgbaToYuv420, WithinOneLevelOfSwscaleWithTheEncodersFlags) {
  for (const bool vectors : {true, false}) {
    for (const auto& [w, h] : {std::pair{1280, 720}, {16, 14}, {34, 20}, {130, 36}}) {
      SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + (vectors ? " vectors" : ""));
      for (const auto& rgba : {Random(w, h, 11), RenderedLike(w, h)}) {
        const Planes ours = Convert(rgba, w, h, vectors), theirs = Swscale(rgba, w, h);
        EXPECT_LE(MaxDifference(ours.y, theirs.y), 1);
        EXPECT_LE(MaxDifference(ours.u, theirs.u), 1);
        EXPECT_LE(MaxDifference(ours.v, theirs.v), 1);
      }
    }
  }
}

// BT.709 limited range for the primaries and white/black (the 100 % colour bars of
// ITU-R BT.709 at 8 bits): red 63/102/240, green 173/42/26, blue 32/240/118.
TEST(RgbaToYuv420, PrimariesGiveTheBt709ColourBarValues) {
  struct Bar {
    std::uint8_t r, g, b;
    int y, cb, cr;
  };
  for (const Bar& bar :
       {Bar{255, 255, 255, 235, 128, 128}, Bar{0, 0, 0, 16, 128, 128}, Bar{255, 0, 0, 63, 102, 240},
        Bar{0, 255, 0, 173, 42, 26}, Bar{0, 0, 255, 32, 240, 118}}) {
    std::vector<std::uint8_t> rgba;
    for (int i = 0; i < 32 * 16; ++i) rgba.insert(rgba.end(), {bar.r, bar.g, bar.b, 255});
    for (const bool vectors : {true, false}) {
      const Planes out = Convert(rgba, 32, 16, vectors);
      for (const std::uint8_t y : out.y) ASSERT_EQ(y, bar.y);
      for (const std::uint8_t u : out.u) ASSERT_EQ(u, bar.cb);
      for (const std::uint8_t v : out.v) ASSERT_EQ(v, bar.cr);
    }
  }
}

// The chroma filter and its siting, from one blue pixel on black: Cb rises by 112 at the pixel
// (Cb 240 for blue), spread by k(dx / 2) k(dy / 2) / 4 with the Keys cubic k (a = -0.6),
// chroma cosited with even columns and centred between rows 2i and 2i + 1.
TEST(RgbaToYuv420, OneBluePixelSpreadsByTheStretchedKeysCubic) {
  const auto keys = [](double t) {
    constexpr double a = -0.6;
    t = std::abs(t);
    if (t < 1) return (a + 2) * t * t * t - (a + 3) * t * t + 1;
    if (t < 2) return a * t * t * t - 5 * a * t * t + 8 * a * t - 4 * a;
    return 0.0;
  };
  const int w = 64, h = 32;
  for (const auto& [px, py] : {std::pair{20, 12}, {21, 13}, {30, 17}}) {
    SCOPED_TRACE(std::to_string(px) + "," + std::to_string(py));
    std::vector<std::uint8_t> rgba(static_cast<std::size_t>(4 * w * h), 0);
    for (int i = 0; i < w * h; ++i) rgba[static_cast<std::size_t>(4 * i + 3)] = 255;
    rgba[static_cast<std::size_t>(4 * (py * w + px) + 2)] = 255;
    const Planes out = Convert(rgba, w, h, true);
    for (int i = 0; i < h / 2; ++i)
      for (int j = 0; j < w / 2; ++j) {
        const double weight = keys((px - 2.0 * j) / 2) * keys((py - (2.0 * i + 0.5)) / 2) / 4;
        EXPECT_NEAR(out.u[static_cast<std::size_t>(i * (w / 2) + j)], 128 + 112 * weight, 0.51)
            << "chroma sample " << j << "," << i;
      }
  }
}

}  // namespace
}  // namespace crashreel::internal
