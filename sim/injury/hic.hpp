#pragma once
/// @file
/// Head Injury Criterion on a sampled signal, exact for the piecewise-linear signal through the
/// samples:
///   HIC = max over samples t1 < t2 with t2 - t1 <= W of (t2 - t1) * [mean of a on [t1, t2]]^2.5
/// with the mean from trapezoid prefix sums (the exact integral of the piecewise-linear signal).
/// Windows whose mean is zero or negative are skipped. a is in g, t in seconds.

#include <limits>
#include <optional>
#include <span>

namespace crashreel::injury {

inline constexpr double kHic15Window = 0.015;  ///< s
inline constexpr double kHic36Window = 0.036;  ///< s
inline constexpr double kUnlimitedWindow = std::numeric_limits<double>::infinity();

struct HicOptions {
  /// Longest window t2 - t1 in seconds (kUnlimitedWindow: any). Sample times decoded from
  /// decimal text are allowed a slack of 1e-9 of the window.
  double window = kHic36Window;
  /// Search only inside [from, to] (e.g. the FAR head-contact period). Ends that fall between
  /// samples become window ends by linear interpolation of the signal.
  std::optional<double> from, to;
};

struct HicResult {
  double hic = 0;         ///< 0 when no window has a positive mean
  double t1 = 0, t2 = 0;  ///< the window, s (both 0 when !found)
  bool found = false;
};

/// Throws crashreel::Error when [from, to] is empty or outside the record. Requires (assertion)
/// t strictly increasing, t.size() == a.size() >= 2.
///
/// Cost: O(N) bounds, then full rows of O(W) only for window starts whose bound can beat the
/// best window so far (see hic.cpp); the answer equals the exhaustive search.
HicResult Hic(std::span<const double> t, std::span<const double> a, const HicOptions& options = {});

/// HIC of one window [t[i], t[j]] (0 when its mean is not positive); for tests and reports.
double HicOfWindow(std::span<const double> t, std::span<const double> a, std::size_t i,
                   std::size_t j);

}  // namespace crashreel::injury
