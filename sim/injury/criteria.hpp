#pragma once
/// @file
/// Severity Index, 3 ms clip and Dynamic Response Index of a sampled acceleration, each exact
/// for the piecewise-linear signal through the samples. Accelerations in g, times in seconds.

#include <span>

namespace crashreel::injury {

/// Gadd Severity Index SI = integral of a^2.5 dt over the record (g^2.5 s). Negative parts of
/// a signed channel contribute nothing (a^2.5 is taken of max(a, 0)), as HIC skips negative
/// windows; pass a resultant for the usual definition.
double SeverityIndex(std::span<const double> t, std::span<const double> a);

/// Length of the 3 ms clip, s.
inline constexpr double kClipDuration = 0.003;

/// 3 ms clip, cumulative definition: the highest level L such that the signal is at or above L
/// for a total time of at least `duration` (not necessarily in one piece). Throws
/// crashreel::Error when the record is shorter than `duration`.
double ClipCumulative(std::span<const double> t, std::span<const double> a,
                      double duration = kClipDuration);

/// 3 ms clip, continuous definition: the highest level exceeded throughout one interval of
/// length `duration`, i.e. the maximum over windows [s, s + duration] of the minimum of the
/// signal on the window (window starts anywhere, not only at samples).
double ClipContinuous(std::span<const double> t, std::span<const double> a,
                      double duration = kClipDuration);

/// The DRI model: x'' + 2 zeta omega x' + omega^2 x = a(t), from rest.
inline constexpr double kDriOmega = 52.9;  ///< rad/s
inline constexpr double kDriZeta = 0.224;

struct DriResult {
  double dri = 0;   ///< omega^2 x_max / g: a in g gives it directly
  double time = 0;  ///< of x_max, s
};

/// Dynamic Response Index of the spinal acceleration a (g, positive in the direction that
/// compresses the spine). The linear ODE is integrated exactly over each sample interval for
/// the linear input, and the maximum inside an interval is found where x' = 0.
DriResult Dri(std::span<const double> t, std::span<const double> a, double omega = kDriOmega,
              double zeta = kDriZeta);

}  // namespace crashreel::injury
