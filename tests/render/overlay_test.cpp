#include "render/overlay.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "sim/kinematics/error.hpp"
#include "tests/image_support.hpp"
#include "tests/test_support.hpp"

namespace crashreel::render {
namespace {

using ::testing::HasSubstr;

const Eigen::Vector3f kWhite{1, 1, 1};
const Eigen::Vector3f kBlack{0, 0, 0};

Image Filled(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  Image image(w, h);
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    image.rgba[i] = r, image.rgba[i + 1] = g, image.rgba[i + 2] = b, image.rgba[i + 3] = 255;
  }
  return image;
}

// Bounding box (inclusive) of the pixels where `after` differs from `before`.
struct Bounds {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  int count = 0;
  bool Empty() const { return count == 0; }
  int Width() const { return x1 - x0 + 1; }
  int Height() const { return y1 - y0 + 1; }
};

Bounds Changed(const Image& before, const Image& after) {
  Bounds b;
  for (int y = 0; y < after.height; ++y) {
    for (int x = 0; x < after.width; ++x) {
      if (std::memcmp(before.Pixel(x, y), after.Pixel(x, y), 4) == 0) continue;
      b.x0 = std::min(b.x0, x), b.y0 = std::min(b.y0, y);
      b.x1 = std::max(b.x1, x), b.y1 = std::max(b.y1, y);
      ++b.count;
    }
  }
  return b;
}

// Bounds of pixels darker than `threshold` in the red channel (ink of dark text on white).
Bounds Darker(const Image& image, int threshold) {
  Bounds b;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.Pixel(x, y)[0] >= threshold) continue;
      b.x0 = std::min(b.x0, x), b.y0 = std::min(b.y0, y);
      b.x1 = std::max(b.x1, x), b.y1 = std::max(b.y1, y);
      ++b.count;
    }
  }
  return b;
}

// Draws onto a white 640x360 frame (white background: the box is invisible, only ink changes).
Bounds InkOnWhite(const TextOverlay& overlay, const std::vector<TextItem>& items, int w = 640,
                  int h = 360) {
  const Image before = Filled(w, h, 255, 255, 255);
  Image after = before;
  overlay.Draw(items, &after);
  return Changed(before, after);
}

// ---- time format ------------------------------------------------------------------------------

TEST(CheckTimeFormat, AcceptsOneFloatingConversion) {
  for (const char* good :
       {"t = %.3f s", "%f", "%F", "%g", "%G", "%e", "%E", "%6.1f", "%-8.2f|", "%+.3e", "%#g",
        "%08.3f", "% .2f", "%lf", "%.f", "100%% at %.1f ms", "%%%f%%", "%99.99f", "t\n%.2f"}) {
    EXPECT_EQ(CheckTimeFormat(good), std::nullopt) << good;
  }
}

struct BadFormat {
  std::string format;
  std::string message;  // a substring of the expected message
};

void PrintTo(const BadFormat& row, std::ostream* os) { *os << testing::PrintToString(row.format); }

class CheckTimeFormatBad : public ::testing::TestWithParam<BadFormat> {};

TEST_P(CheckTimeFormatBad, SaysWhatIsWrong) {
  const auto message = CheckTimeFormat(GetParam().format);
  ASSERT_TRUE(message.has_value()) << GetParam().format;
  EXPECT_THAT(*message, HasSubstr(GetParam().message));
}

INSTANTIATE_TEST_SUITE_P(
    Table, CheckTimeFormatBad,
    ::testing::Values(BadFormat{"", "has no conversion for the time; use %f, %e or %g"},
                      BadFormat{"t = s", "has no conversion for the time"},
                      BadFormat{"100%%", "has no conversion for the time"},
                      BadFormat{"%f %f", "has more than one conversion ('%f', then '%f')"},
                      BadFormat{"%.3f s (%g)", "has more than one conversion ('%.3f', then '%g')"},
                      BadFormat{"t = %s", "'%s' cannot format the time"},
                      BadFormat{"%d ms", "'%d' cannot format the time"},
                      BadFormat{"%n%f", "'%n' cannot format the time"},
                      BadFormat{"%x", "'%x' cannot format the time"},
                      BadFormat{"%a", "'%a' cannot format the time"},
                      BadFormat{"%*f", "'%*': '*' widths and precisions are not allowed"},
                      BadFormat{"%.*f", "'%.*': '*' widths and precisions are not allowed"},
                      BadFormat{"t = %.3",
                                "ends inside the conversion '%.3'; write %% for a literal"},
                      BadFormat{"%f 100%", "ends inside the conversion '%'"},
                      BadFormat{"%Lf", "'%L': length modifiers are not allowed"},
                      BadFormat{"%llf", "'%ll': length modifiers are not allowed"},
                      BadFormat{"%hf", "'%h': length modifiers are not allowed"},
                      BadFormat{"%100f", "'%100': the width 100 is larger than 99"},
                      BadFormat{"%.100f", "'%.100': the precision 100 is larger than 99"},
                      BadFormat{"%1$f", "'%1$': positional arguments are not allowed"},
                      BadFormat{std::string("%f\0%s", 5), "contains a NUL byte"}));

TEST(FormatTime, Values) {
  EXPECT_EQ(FormatTime("t = %.3f s", 0.073), "t = 0.073 s");
  EXPECT_EQ(FormatTime("t = %.3f s", 73 / 1000.0), "t = 0.073 s");
  EXPECT_EQ(FormatTime("%g", 0.5), "0.5");
  EXPECT_EQ(FormatTime("%.2e", 0.073), "7.30e-02");
  EXPECT_EQ(FormatTime("%6.1f|", 0.073), "   0.1|");
  EXPECT_EQ(FormatTime("%-6.1f|", 0.073), "0.1   |");
  EXPECT_EQ(FormatTime("100%% %.0f", 2.0), "100% 2");
  EXPECT_EQ(FormatTime("%lf", 1.5), "1.500000");
}

TEST(FormatTime, UnitScale) {
  EXPECT_EQ(FormatTime("t = %.1f ms", 0.0731, 1000), "t = 73.1 ms");
  EXPECT_EQ(FormatTime("%.0f ms", 0.25, 1000), "250 ms");
  EXPECT_EQ(FormatTime("%g ms", 1.0 / 30, 1000), "33.3333 ms");
}

TEST(FormatTime, Rounding) {
  EXPECT_EQ(FormatTime("%.3f", 0.0729999), "0.073");
  EXPECT_EQ(FormatTime("%.3f", 0.0734999), "0.073");
  EXPECT_EQ(FormatTime("%.3f", 0.0735001), "0.074");
  // printf rounds the binary value: 0.0725 is stored as 0.07249999..., so it rounds down.
  EXPECT_EQ(FormatTime("%.3f", 0.0725), "0.072");
  EXPECT_EQ(FormatTime("%.3f", 1.0 / 3), "0.333");
}

TEST(FormatTime, NoNegativeZero) {
  EXPECT_EQ(FormatTime("%.3f", -0.0), "0.000");
  EXPECT_EQ(FormatTime("%.3f", -0.0004), "0.000");
  EXPECT_EQ(FormatTime("%+.1f", -0.01), "+0.0");
  EXPECT_EQ(FormatTime("%.3f", -0.01), "-0.010");  // pre-trigger times stay negative
  EXPECT_EQ(FormatTime("%g", -1e-20), "-1e-20");   // not zero at %g's precision
}

// ---- fonts and sizes --------------------------------------------------------------------------

TEST(TextOverlay, FindsDejaVu) {
  const TextOverlay overlay(360, kWhite);
  EXPECT_THAT(overlay.FontFile(), HasSubstr("DejaVuSans"));
  EXPECT_TRUE(std::filesystem::exists(overlay.FontFile()));
}

TEST(TextOverlay, SizeScalesWithHeightWithAFloor) {
  EXPECT_EQ(TextOverlay(360, kWhite).PixelSize(), 15);
  EXPECT_EQ(TextOverlay(720, kWhite).PixelSize(), 30);
  EXPECT_EQ(TextOverlay(2160, kWhite).PixelSize(), 90);
  EXPECT_EQ(TextOverlay(180, kWhite).PixelSize(), 13);
  EXPECT_EQ(TextOverlay(40, kWhite).PixelSize(), 13);
  EXPECT_EQ(TextOverlay(720, kWhite).Margin(), 15);
  EXPECT_EQ(TextOverlay(2160, kWhite).Margin(), 45);
}

TEST(TextOverlay, CapHeightIsLegibleAtSmallAndLargeSizes) {
  // DejaVu Sans caps are 0.73 em: 11 px at 360 lines, 66 px at 2160. Counted where coverage is
  // at least half (red channel below 128 on white).
  struct Case {
    int w, h, min_cap, max_cap;
  };
  for (const Case& c : {Case{640, 360, 10, 12}, Case{3840, 2160, 63, 68}}) {
    const TextOverlay overlay(c.h, kWhite);
    Image image = Filled(c.w, c.h, 255, 255, 255);
    overlay.Draw({{"HHH", TextAnchor::kTopLeft}}, &image);
    const Bounds ink = Darker(image, 128);
    ASSERT_FALSE(ink.Empty());
    EXPECT_GE(ink.Height(), c.min_cap) << c.h;
    EXPECT_LE(ink.Height(), c.max_cap) << c.h;
  }
}

TEST(TextOverlay, MissingFamilyIsAnErrorNamingIt) {
  try {
    TextOverlay overlay(360, kWhite, {true, "Crashreel No Such Family"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no font of family 'Crashreel No Such Family'"));
    EXPECT_THAT(e.what(), HasSubstr("install fonts-dejavu-core"));
  }
}

TEST(TextOverlay, MissingOrBadFontFileIsAnError) {
  try {
    TextOverlay overlay(360, kWhite, {true, "/nonexistent/crashreel.ttf"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot open '/nonexistent/crashreel.ttf' as a font"));
  }
  const auto not_a_font = test::SourcePath("tests/CMakeLists.txt").string();
  try {
    TextOverlay overlay(360, kWhite, {true, not_a_font});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot open '" + not_a_font + "' as a font"));
  }
}

TEST(TextOverlay, AcceptsAFontFileAndABoldPattern) {
  EXPECT_NO_THROW(TextOverlay(360, kWhite, {true, "DejaVu Sans:bold"}));
  const TextOverlay bold(360, kWhite, {true, "DejaVu Sans:bold"});
  EXPECT_THAT(bold.FontFile(), HasSubstr("Bold"));
  const TextOverlay by_file(360, kWhite, {true, bold.FontFile()});
  EXPECT_EQ(by_file.FontFile(), bold.FontFile());
}

// ---- placement --------------------------------------------------------------------------------

TEST(TextOverlay, EachAnchorLandsInItsCornerOrEdge) {
  const TextOverlay overlay(360, kWhite);
  const int w = 640, h = 360, m = overlay.Margin(), size = overlay.PixelSize();
  ASSERT_EQ(m, 8);
  for (TextAnchor anchor :
       {TextAnchor::kTopLeft, TextAnchor::kTopCenter, TextAnchor::kTopRight,
        TextAnchor::kBottomLeft, TextAnchor::kBottomCenter, TextAnchor::kBottomRight}) {
    SCOPED_TRACE(static_cast<int>(anchor));
    const Bounds b = InkOnWhite(overlay, {{"t = 0.073 s", anchor}});
    ASSERT_FALSE(b.Empty());
    // One line of 11 characters at 15 px: about 80 px wide, at most one line high.
    EXPECT_GT(b.Width(), 5 * size);
    EXPECT_LT(b.Width(), 7 * size);
    EXPECT_LE(b.Height(), size);
    const bool top = anchor == TextAnchor::kTopLeft || anchor == TextAnchor::kTopCenter ||
                     anchor == TextAnchor::kTopRight;
    if (top) {
      EXPECT_GE(b.y0, m);
      EXPECT_LE(b.y0, m + size);
    } else {
      EXPECT_LE(b.y1, h - 1 - m);
      EXPECT_GE(b.y1, h - 1 - m - size);
    }
    switch (anchor) {
      case TextAnchor::kTopLeft:
      case TextAnchor::kBottomLeft:
        EXPECT_GE(b.x0, m);
        EXPECT_LE(b.x0, m + size / 2);
        break;
      case TextAnchor::kTopRight:
      case TextAnchor::kBottomRight:
        EXPECT_LE(b.x1, w - 1 - m);
        EXPECT_GE(b.x1, w - 1 - m - size / 2);
        break;
      default:
        EXPECT_NEAR((b.x0 + b.x1) / 2.0, w / 2.0, 3);
    }
  }
}

TEST(TextOverlay, NothingOutsideTheMarginsIsTouched) {
  // Black geometry under a white background colour makes the boxes visible too; a title far
  // wider than the frame and a stack of lines at every anchor push against every edge.
  const TextOverlay overlay(180, kWhite);
  const int m = overlay.Margin();
  const Image before = Filled(320, 180, 0, 0, 0);
  Image after = before;
  std::vector<TextItem> items;
  for (TextAnchor anchor :
       {TextAnchor::kTopLeft, TextAnchor::kTopCenter, TextAnchor::kTopRight,
        TextAnchor::kBottomLeft, TextAnchor::kBottomCenter, TextAnchor::kBottomRight}) {
    items.push_back(
        {"Sled test 16 g, seat row 2, Jjy|gq, far wider than the frame itself", anchor});
    items.push_back({"a\nb\nc\nd\ne\nf", anchor});
  }
  overlay.Draw(items, &after);
  const Bounds b = Changed(before, after);
  ASSERT_FALSE(b.Empty());
  EXPECT_EQ(b.x0, m);
  EXPECT_EQ(b.y0, m);
  EXPECT_EQ(b.x1, 320 - 1 - m);
  EXPECT_EQ(b.y1, 180 - 1 - m);
}

TEST(TextOverlay, EmptyItemsDrawNothing) {
  const TextOverlay overlay(180, kWhite);
  const Image before = Filled(320, 180, 0, 0, 0);  // a box would show over black
  Image after = before;
  overlay.Draw({}, &after);
  overlay.Draw({{"", TextAnchor::kTopLeft},
                {" ", TextAnchor::kTopRight},
                {"\n\t\n", TextAnchor::kBottomCenter}},
               &after);
  EXPECT_EQ(after.rgba, before.rgba);
}

TEST(TextOverlay, TinyImagesAreLeftAlone) {
  const TextOverlay overlay(180, kWhite);
  Image image = Filled(10, 10, 0, 0, 0);
  const Image before = image;
  overlay.Draw({{"t = 0.073 s", TextAnchor::kTopLeft}}, &image);  // margins meet: no room
  EXPECT_EQ(image.rgba, before.rgba);
}

TEST(TextOverlay, LinesAndItemsAtOneAnchorStackInOrder) {
  const TextOverlay overlay(360, kWhite);
  const Bounds one = InkOnWhite(overlay, {{"AB", TextAnchor::kBottomLeft}});
  const Bounds two = InkOnWhite(overlay, {{"AB\nCD", TextAnchor::kBottomLeft}});
  const Bounds items =
      InkOnWhite(overlay, {{"AB", TextAnchor::kBottomLeft}, {"CD", TextAnchor::kBottomLeft}});
  // The second line sits on the bottom margin; the first moves up by a line.
  EXPECT_NEAR(two.Height(), one.Height() + 17, 1);  // DejaVu's line height at 15 px
  EXPECT_EQ(two.y1, one.y1);
  EXPECT_EQ(items.x0, two.x0);
  EXPECT_EQ(items.y0, two.y0);
  EXPECT_EQ(items.y1, two.y1);
  EXPECT_EQ(items.count, two.count);
}

TEST(TextOverlay, BoxWidthFollowsAdvancesSoStampsDoNotJitter) {
  // Over black geometry (white background colour) the box is what changes most; its extent must
  // be the same for every time value, since DejaVu's digits all have one advance.
  const TextOverlay overlay(720, kWhite);
  const Image before = Filled(1280, 720, 0, 0, 0);
  Bounds first;
  for (const double t : {0.0, 0.073, 0.111, 0.148, 0.999}) {
    Image after = before;
    overlay.Draw({{FormatTime("t = %.3f s", t), TextAnchor::kTopRight}}, &after);
    const Bounds b = Changed(before, after);
    if (t == 0.0) first = b;
    EXPECT_EQ(b.x0, first.x0) << t;
    EXPECT_EQ(b.x1, first.x1) << t;
    EXPECT_EQ(b.y0, first.y0) << t;
    EXPECT_EQ(b.y1, first.y1) << t;
  }
}

TEST(TextOverlay, KerningNarrowsTo) {
  // Box widths are advances + 2 padding, so box(To) - box(T) - box(o) + 2 padding is the
  // kerning of T and o: DejaVu Sans kerns them by -5 px at 30 px.
  const TextOverlay overlay(720, kWhite);
  const Image before = Filled(1280, 720, 0, 0, 0);
  auto box_width = [&](const char* text) {
    Image after = before;
    overlay.Draw({{text, TextAnchor::kTopLeft}}, &after);
    return Changed(before, after).Width();
  };
  const int pad = 8;  // round(30 / 4)
  const int kerning = box_width("To") - box_width("T") - box_width("o") + 2 * pad;
  EXPECT_LE(kerning, -3);
  EXPECT_GE(kerning, -7);
}

// ---- pixels -----------------------------------------------------------------------------------

TEST(TextOverlay, AntiAliased) {
  const TextOverlay overlay(360, kWhite);
  Image image = Filled(640, 360, 255, 255, 255);
  overlay.Draw({{"t = 0.073 s  Sled 16 g", TextAnchor::kTopLeft}}, &image);
  int full = 0, partial = 0;
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    const int v = image.rgba[i];
    EXPECT_TRUE(v == image.rgba[i + 1] && v == image.rgba[i + 2]);  // grey only
    full += v == 0;
    partial += v > 0 && v < 255;
  }
  EXPECT_GT(full, 50);
  // Edges are blended: many intermediate levels (most stems at 15 px are 1-2 px wide).
  EXPECT_GT(partial, full / 2);
}

TEST(TextOverlay, ContrastsWithTheBackground) {
  struct Case {
    Eigen::Vector3f background;
    bool dark_text;
  };
  for (const Case& c : {Case{kWhite, true}, Case{kBlack, false}, Case{{0.2f, 0.2f, 0.25f}, false},
                        Case{{0.9f, 0.8f, 0.3f}, true}, Case{{0.0f, 0.0f, 0.8f}, false}}) {
    SCOPED_TRACE(testing::PrintToString(c.background.transpose()));
    const TextOverlay overlay(360, c.background);
    const auto r = static_cast<std::uint8_t>(std::lround(c.background.x() * 255));
    const auto g = static_cast<std::uint8_t>(std::lround(c.background.y() * 255));
    const auto b = static_cast<std::uint8_t>(std::lround(c.background.z() * 255));
    const Image before = Filled(640, 360, r, g, b);
    Image after = before;
    overlay.Draw({{"t = 0.073 s", TextAnchor::kTopLeft}}, &after);
    const int text = c.dark_text ? 0 : 255;
    EXPECT_GT(test::CountColor(after, text, text, text), 20);
    // Every changed pixel moved from the background towards the text colour.
    int changed = 0;
    for (int y = 0; y < 360; ++y) {
      for (int x = 0; x < 640; ++x) {
        const std::uint8_t* p = after.Pixel(x, y);
        const std::uint8_t* q = before.Pixel(x, y);
        if (std::memcmp(p, q, 3) == 0) continue;
        ++changed;
        for (int k = 0; k < 3; ++k) {
          if (c.dark_text)
            EXPECT_LE(p[k], q[k]);
          else
            EXPECT_GE(p[k], q[k]);
        }
      }
    }
    EXPECT_GT(changed, 100);
  }
}

TEST(TextOverlay, BoxKeepsTextReadableOverGeometry) {
  // Dark text for a white background, drawn over black geometry: without the box the text is
  // invisible; with it the box is 60 % white and the ink is darker than the box.
  const Image before = Filled(640, 360, 0, 0, 0);
  Image plain = before;
  TextOverlay(360, kWhite, {false, "DejaVu Sans"}).Draw({{"t = 0.073 s"}}, &plain);
  EXPECT_EQ(plain.rgba, before.rgba);

  Image boxed = before;
  const TextOverlay overlay(360, kWhite);
  overlay.Draw({{"t = 0.073 s"}}, &boxed);
  const Bounds box = Changed(before, boxed);
  ASSERT_FALSE(box.Empty());
  const int m = overlay.Margin();
  EXPECT_EQ(box.x0, m);
  EXPECT_EQ(box.y0, m);
  int box_grey = 0, ink = 0, other = 0;
  for (int y = box.y0; y <= box.y1; ++y) {
    for (int x = box.x0; x <= box.x1; ++x) {
      const int v = boxed.Pixel(x, y)[0];
      box_grey += v == 153;
      ink += v < 60;  // clearly darker than the box
      other += v > 153;
    }
  }
  EXPECT_GT(box_grey, box.Width() * box.Height() / 2);
  EXPECT_GT(ink, 30);
  EXPECT_EQ(other, 0);  // nothing lighter than the box: the text is dark on it
  EXPECT_EQ(boxed.Pixel(box.x0, box.y0)[3], 255);
}

TEST(TextOverlay, NonAsciiGlyphs) {
  const TextOverlay overlay(720, kWhite);
  auto ink = [&](const char* text) {
    return InkOnWhite(overlay, {{text, TextAnchor::kTopLeft}}, 1280, 720);
  };
  // U+10FFFD (private use) is not in DejaVu: it draws the .notdef box.
  const Bounds notdef = ink("\xF4\x8F\xBF\xBD");
  ASSERT_FALSE(notdef.Empty());
  const Bounds u = ink("u"), u_umlaut = ink("\xC3\xBC");  // ü
  const Bounds micro = ink("\xC2\xB5");                   // µ
  const Bounds o = ink("o"), degree = ink("\xC2\xB0");    // °
  ASSERT_FALSE(u_umlaut.Empty());
  EXPECT_LT(u_umlaut.y0, u.y0 - 3);  // the dots sit above the u
  EXPECT_EQ(u_umlaut.y1, u.y1);
  EXPECT_GT(micro.y1, u.y1 + 3);  // µ has a descender
  EXPECT_NE(micro.count, notdef.count);
  EXPECT_LT(degree.y1, (o.y0 + o.y1) / 2);  // ° floats above the x-height middle
  EXPECT_NE(degree.count, notdef.count);
  // Malformed UTF-8 draws U+FFFD, not nothing and not a crash.
  EXPECT_FALSE(ink("a\xFF\xFE").Empty());
  EXPECT_FALSE(ink("\xE2\x82").Empty());
}

TEST(TextOverlay, GoldenStampAndTitle) {
  // 320x180 (13 px font): a white frame, a dark grey "seat" block reaching under the time
  // stamp, a title with non-ASCII characters at the top left and the stamp at the bottom right.
  Image image = Filled(320, 180, 255, 255, 255);
  for (int y = 100; y < 180; ++y) {
    for (int x = 180; x < 300; ++x) {
      std::uint8_t* p = image.Pixel(x, y);
      p[0] = 60, p[1] = 70, p[2] = 90;
    }
  }
  const TextOverlay overlay(180, kWhite);
  overlay.Draw({{"Sled 16 g \xE2\x80\x93 M\xC3\xBCller, 20 \xC2\xB0"
                 "C",
                 TextAnchor::kTopLeft},
                {FormatTime("t = %.3f s", 0.073), TextAnchor::kBottomRight}},
               &image);
  // Exact here; the slack admits FreeType point releases that move a few edge pixels by a
  // level or two (hinting and rasteriser rounding), never a moved or missing glyph.
  const std::string failure = test::MatchesBaseline(image, "overlay_stamp_title", {8, 0.002});
  EXPECT_EQ(failure, "");
}

TEST(TextOverlay, DrawIsCheapPerFrame) {
  // The per-frame cost at 1280x720 for a 20-character stamp (formatting included), after the
  // first frame has filled the glyph cache. Reported; the bound only catches gross regressions
  // (a debug or sanitizer build is far slower than Release, which takes well under 0.1 ms).
  const TextOverlay overlay(720, kWhite);
  Image image = Filled(1280, 720, 255, 255, 255);
  overlay.Draw({{FormatTime("t = %8.4f s (sim)", 0), TextAnchor::kTopLeft}}, &image);
  ASSERT_EQ(FormatTime("t = %8.4f s (sim)", 0.0731).size(), 20u);
  constexpr int kFrames = 2000;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kFrames; ++i) {
    overlay.Draw({{FormatTime("t = %8.4f s (sim)", i / 1000.0), TextAnchor::kBottomRight}}, &image);
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() /
      kFrames;
  RecordProperty("draw_ms_per_frame", std::to_string(ms));
  std::printf("[ overlay  ] Draw at 1280x720, 20-character stamp: %.4f ms per frame\n", ms);
  EXPECT_LT(ms, 5.0);
}

}  // namespace
}  // namespace crashreel::render
