#pragma once
/// @file
/// SAE J211-1 (Appendix C) channel frequency class filters: a 2-pole Butterworth low-pass
/// digital filter run forward and then backward (phaseless, 4-pole overall), with the data
/// padded at both ends so the filter starts settled.

#include <span>
#include <vector>

namespace crashreel::injury {

/// The classes J211-1 names; others are accepted by the filter too.
inline constexpr int kCfcClasses[] = {60, 180, 600, 1000};

/// Design frequency over the class: w_d = 2 pi CFC * factor.
enum class CfcConstant {
  kSaeJ211,  ///< 2.0775 (SAE J211-1 Appendix C)
  kIso6487,  ///< 1.25 * 5/3 = 2.08333 (ISO 6487)
};

/// End padding before filtering.
enum class CfcPadding {
  /// Point reflection about each end value (2 x[0] - x[k]): keeps the end value and slope, so
  /// neither pass starts with a step. Length: ten time constants of the 2-pole section, at
  /// most the record less one sample.
  kReflect,
  kNone,  ///< zero initial state, the raw recursion of Appendix C
};

struct CfcOptions {
  CfcConstant constant = CfcConstant::kSaeJ211;
  CfcPadding padding = CfcPadding::kReflect;
};

/// Coefficients of y_t = a0 x_t + a1 x_{t-1} + a2 x_{t-2} + b1 y_{t-1} + b2 y_{t-2}.
struct CfcCoefficients {
  double a0, a1, a2, b1, b2;
};

/// Coefficients for a class at sample interval `dt` (s). Throws crashreel::Error when the
/// design frequency is at or above the Nyquist frequency (tan(w_d T / 2) not positive finite).
CfcCoefficients CfcDesign(double cfc, double dt, CfcConstant constant = CfcConstant::kSaeJ211);

/// Filters uniformly sampled data (sample interval dt, s).
std::vector<double> CfcFilter(std::span<const double> x, double dt, double cfc,
                              const CfcOptions& options = {});

/// The uniform sample interval of `t`; throws crashreel::Error naming `what` when the samples
/// are not uniform within 1e-4 of the interval (filters need uniform sampling).
double UniformInterval(std::span<const double> t, const char* what);

/// Elementwise sqrt(x^2 + y^2 + z^2) of one, two or three equally long channels.
std::vector<double> Resultant(std::span<const std::span<const double>> components);

}  // namespace crashreel::injury
