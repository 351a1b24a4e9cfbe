#pragma once
/// @file
/// Sled pulses: the sled's deceleration along its track as a function of time, with its
/// velocity and displacement integrated exactly (the pulse is piecewise linear).

#include <string>
#include <string_view>
#include <vector>

namespace crashreel::dynamics {

/// Deceleration samples (s, m/s²; positive slows the sled), linear between samples, zero
/// outside them.
class Pulse {
 public:
  Pulse() = default;
  /// Times must strictly increase.
  Pulse(std::vector<double> times, std::vector<double> decelerations);

  /// Ideal triangle: rises to `peak` (m/s²) at `rise` (s), falls to zero at `duration` (s).
  static Pulse Triangle(double peak, double rise, double duration);
  /// Trapezoid: ramps up over `rise`, holds `peak` for `plateau`, ramps down over `fall`.
  static Pulse Trapezoid(double peak, double rise, double plateau, double fall);
  /// Ideal triangle of a test row: peak g at the time to peak, ending at T = 2 dV / (G g).
  static Pulse IdealTriangle(double delta_v, double peak_g, double time_to_peak);

  double Deceleration(double t) const;
  /// The speed lost by time t (m/s), exact for the piecewise-linear pulse.
  double SpeedLost(double t) const;
  /// The distance lost by time t relative to constant speed (m): ∫0^t SpeedLost.
  double DistanceLost(double t) const;
  double DeltaV() const { return SpeedLost(End()); }
  double End() const { return times_.empty() ? 0.0 : times_.back(); }
  double Peak() const;

  const std::vector<double>& times() const { return times_; }
  const std::vector<double>& decelerations() const { return decelerations_; }

 private:
  std::vector<double> times_, decelerations_;
  std::vector<double> dv_, dx_;  // SpeedLost and DistanceLost at each sample
};

/// A named row of the FAR 25.562/23.562 table (../shared/reference) as an ideal triangle.
struct NamedPulse {
  std::string_view name;
  double delta_v_ft_s;
  double peak_g;
  double time_to_peak_s;
  double seat_pitch_deg;  ///< the test's orientation (pitch only; yaw is out of the sagittal plane)
  std::string_view orientation;
};
const std::vector<NamedPulse>& NamedPulses();
/// nullptr when `name` is not a row.
const NamedPulse* FindNamedPulse(std::string_view name);

/// The sled's motion in the ground frame for an initial speed along +x and a pulse.
struct SledMotion {
  Pulse pulse;
  double initial_speed = 0;  ///< m/s along the track (+x ground)
  double pitch = 0;          ///< rad, the sled (seat) frame pitched nose up about y
  /// Position along the track, velocity and acceleration (m, m/s, m/s²), ground +x. The sled
  /// never reverses: once stopped it stays.
  double Position(double t) const;
  double Velocity(double t) const;
  double Acceleration(double t) const;
  /// When the sled stops (infinity when the pulse ends with the sled still moving).
  double StopTime() const;
};

}  // namespace crashreel::dynamics
