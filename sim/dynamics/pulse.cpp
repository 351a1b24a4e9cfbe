#include "sim/dynamics/pulse.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/dynamics/occupant.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel::dynamics {

Pulse::Pulse(std::vector<double> times, std::vector<double> decelerations)
    : times_(std::move(times)), decelerations_(std::move(decelerations)) {
  CRASHREEL_ASSERT(times_.size() == decelerations_.size() && !times_.empty());
  dv_.assign(times_.size(), 0.0);
  dx_.assign(times_.size(), 0.0);
  // Before the first sample the pulse is zero; a first sample after t = 0 starts a ramp from 0
  // only if its value is 0, otherwise it is a step (the table's own business).
  dx_[0] = 0;
  for (std::size_t i = 1; i < times_.size(); ++i) {
    CRASHREEL_ASSERT(times_[i] > times_[i - 1]);
    const double h = times_[i] - times_[i - 1], a0 = decelerations_[i - 1], a1 = decelerations_[i];
    dv_[i] = dv_[i - 1] + 0.5 * h * (a0 + a1);
    dx_[i] = dx_[i - 1] + dv_[i - 1] * h + h * h * (a0 / 3 + a1 / 6);
  }
}

Pulse Pulse::Triangle(double peak, double rise, double duration) {
  CRASHREEL_ASSERT(rise >= 0 && duration > rise);
  if (rise == 0) return Pulse({0, duration}, {peak, 0});
  return Pulse({0, rise, duration}, {0, peak, 0});
}

Pulse Pulse::Trapezoid(double peak, double rise, double plateau, double fall) {
  CRASHREEL_ASSERT(rise > 0 && plateau >= 0 && fall > 0);
  if (plateau == 0) return Pulse({0, rise, rise + fall}, {0, peak, 0});
  return Pulse({0, rise, rise + plateau, rise + plateau + fall}, {0, peak, peak, 0});
}

Pulse Pulse::IdealTriangle(double delta_v, double peak_g, double time_to_peak) {
  const double peak = peak_g * kStandardGravity;
  return Triangle(peak, time_to_peak, 2 * delta_v / peak);
}

double Pulse::Deceleration(double t) const {
  if (times_.empty() || t < times_.front() || t > times_.back()) return 0;
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  if (it == times_.end()) return decelerations_.back();
  const auto i = static_cast<std::size_t>(it - times_.begin());
  const double s = (t - times_[i - 1]) / (times_[i] - times_[i - 1]);
  return decelerations_[i - 1] + s * (decelerations_[i] - decelerations_[i - 1]);
}

double Pulse::SpeedLost(double t) const {
  if (times_.empty() || t <= times_.front()) return 0;
  if (t >= times_.back()) return dv_.back();
  const auto i = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) -
                                          times_.begin() - 1);
  const double h = t - times_[i], a0 = decelerations_[i];
  const double slope = (decelerations_[i + 1] - a0) / (times_[i + 1] - times_[i]);
  return dv_[i] + a0 * h + 0.5 * slope * h * h;
}

double Pulse::DistanceLost(double t) const {
  if (times_.empty() || t <= times_.front()) return 0;
  if (t >= times_.back()) return dx_.back() + dv_.back() * (t - times_.back());
  const auto i = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) -
                                          times_.begin() - 1);
  const double h = t - times_[i], a0 = decelerations_[i];
  const double slope = (decelerations_[i + 1] - a0) / (times_[i + 1] - times_[i]);
  return dx_[i] + dv_[i] * h + a0 * h * h / 2 + slope * h * h * h / 6;
}

double Pulse::Peak() const {
  double p = 0;
  for (double a : decelerations_) p = std::max(p, std::abs(a));
  return p;
}

const std::vector<NamedPulse>& NamedPulses() {
  static const std::vector<NamedPulse> kRows = {
      {"far25-562-test1", 35, 14, 0.08, 60, "pitched 30 deg (combined down/forward)"},
      {"far25-562-test2", 44, 16, 0.09, 0, "yawed 10 deg (forward)"},
      {"far23-562-test1-first-row", 31, 19, 0.05, 60, "pitched 60 deg"},
      {"far23-562-test1-other-rows", 31, 15, 0.06, 60, "pitched 60 deg"},
      {"far23-562-test2-first-row", 42, 26, 0.05, 0, "yawed 10 deg"},
      {"far23-562-test2-other-rows", 42, 21, 0.06, 0, "yawed 10 deg"},
  };
  return kRows;
}

const NamedPulse* FindNamedPulse(std::string_view name) {
  for (const auto& row : NamedPulses())
    if (row.name == name) return &row;
  return nullptr;
}

double SledMotion::StopTime() const {
  if (initial_speed <= 0) return 0;
  if (pulse.DeltaV() < initial_speed) return std::numeric_limits<double>::infinity();
  double lo = 0, hi = pulse.End();
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (pulse.SpeedLost(mid) < initial_speed ? lo : hi) = mid;
  }
  return hi;
}

double SledMotion::Position(double t) const {
  const double stop = StopTime();
  const double tt = std::min(t, stop);
  return initial_speed * tt - pulse.DistanceLost(tt);
}

double SledMotion::Velocity(double t) const {
  if (t >= StopTime()) return 0;
  return initial_speed - pulse.SpeedLost(t);
}

double SledMotion::Acceleration(double t) const {
  if (t >= StopTime()) return 0;
  return -pulse.Deceleration(t);
}

}  // namespace crashreel::dynamics
