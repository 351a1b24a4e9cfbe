#include "tests/image_support.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "io/png.hpp"
#include "tests/test_support.hpp"

namespace crashreel::test {

Comparison Compare(const Image& a, const Image& b, int channel_tolerance) {
  Comparison c;
  if (a.width != b.width || a.height != b.height) return c;
  c.same_size = true;
  std::size_t differing = 0;
  double squared = 0;
  int max_diff = 0;
  const std::size_t pixels = static_cast<std::size_t>(a.width) * a.height;
  for (std::size_t i = 0; i < pixels; ++i) {
    int pixel_max = 0;
    for (int k = 0; k < 3; ++k) {
      const int d = std::abs(int(a.rgba[i * 4 + k]) - int(b.rgba[i * 4 + k]));
      pixel_max = std::max(pixel_max, d);
      squared += double(d) * d;
    }
    max_diff = std::max(max_diff, pixel_max);
    if (pixel_max > channel_tolerance) ++differing;
  }
  c.diff_fraction = static_cast<double>(differing) / static_cast<double>(pixels);
  c.max_diff = max_diff;
  const double mse = squared / (3.0 * static_cast<double>(pixels));
  c.psnr_db = mse == 0 ? 99.0 : 10 * std::log10(255.0 * 255.0 / mse);
  return c;
}

std::string MatchesBaseline(const Image& actual, const std::string& name, const Tolerance& t) {
  const auto baseline = SourcePath("tests/baselines/" + name + ".png");
  if (const char* update = std::getenv("CRASHREEL_UPDATE_BASELINES"); update && *update == '1') {
    WritePng(baseline, actual);
    return "";
  }
  const auto actual_path =
      std::filesystem::path(CRASHREEL_TEST_OUTPUT_DIR) / (name + ".actual.png");
  if (!std::filesystem::exists(baseline)) {
    WritePng(actual_path, actual);
    return "no baseline " + baseline.string() + "; actual image written to " +
           actual_path.string() + " (run with CRASHREEL_UPDATE_BASELINES=1 to accept it)";
  }
  const Image expected = ReadPng(baseline);
  const Comparison c = Compare(actual, expected, t.max_channel_diff);
  if (c.same_size && c.diff_fraction <= t.max_diff_fraction) return "";
  WritePng(actual_path, actual);
  std::ostringstream s;
  if (!c.same_size) {
    s << "size " << actual.width << "x" << actual.height << " differs from the baseline's "
      << expected.width << "x" << expected.height;
  } else {
    s << c.diff_fraction * 100 << " % of pixels differ by more than " << t.max_channel_diff
      << " (allowed " << t.max_diff_fraction * 100 << " %), max difference " << c.max_diff
      << ", PSNR " << c.psnr_db << " dB";
  }
  s << "; actual image: " << actual_path.string();
  return s.str();
}

int CountColor(const Image& image, int r, int g, int b) {
  int n = 0;
  for (std::size_t i = 0; i + 3 < image.rgba.size(); i += 4)
    n += image.rgba[i] == r && image.rgba[i + 1] == g && image.rgba[i + 2] == b;
  return n;
}

}  // namespace crashreel::test
