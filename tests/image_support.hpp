#pragma once
// Golden-image comparison (after f3d and Filament): a baseline PNG per test under
// tests/baselines/, a stated tolerance, and the actual image saved next to the test output on
// failure. CRASHREEL_UPDATE_BASELINES=1 rewrites the baselines instead of comparing.

#include <string>

#include "sim/kinematics/mesh.hpp"

namespace crashreel::test {

struct Tolerance {
  int max_channel_diff = 0;      ///< a pixel differs when any channel differs by more
  double max_diff_fraction = 0;  ///< allowed fraction of differing pixels
};

struct Comparison {
  bool same_size = false;
  double diff_fraction = 1;  ///< pixels differing by more than the tolerance's channel limit
  int max_diff = 255;        ///< largest channel difference anywhere
  double psnr_db = 0;
};

Comparison Compare(const Image& a, const Image& b, int channel_tolerance);

/// Compares with tests/baselines/<name>.png; returns "" on success, else a description (and
/// writes build/test-output/<name>.actual.png).
std::string MatchesBaseline(const Image& actual, const std::string& name, const Tolerance& t);

/// Count of pixels exactly equal to an RGB colour.
int CountColor(const Image& image, int r, int g, int b);

}  // namespace crashreel::test
