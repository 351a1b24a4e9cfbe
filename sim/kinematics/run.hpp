#pragma once
/// @file
/// A Run: everything one test or simulation produced, in SI, whatever file it came from. The
/// readers (crashreel's own run folder, ISO-MME, C3D, TRC, mapped CSV, ...) produce one; the
/// renderer and the injury criteria consume one; `simulate` produces one and the run folder's
/// files are its serialisation. Units convert at the edges only (sim/kinematics/units.hpp).
///
/// - pose tracks: occupant segments in the sled (vehicle) frame, and the sled frame's own pose
///   in the ground frame (the moving reference frame), each sampled at its own times;
/// - channels: sampled signals (accelerations, forces, ...) with what they measure, where they
///   came from and how they were sampled and filtered;
/// - points: named 3-D trajectories (markers, film targets, nodes) with gaps;
/// - events: named instants or intervals (head contact start and end, ...).

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sim/kinematics/bulk_memory.hpp"
#include "sim/kinematics/pose_track.hpp"
#include "sim/kinematics/units.hpp"

namespace crashreel {

/// Sample times shared by the channels or points recorded together (seconds, strictly
/// increasing). `interval` is the sampling interval when the samples are uniform (to within
/// 1e-6 of it), 0 otherwise: filters need it.
struct TimeBase {
  std::vector<double> times;
  double interval = 0;

  /// Uniform samples t0 + k dt, k = 0..n-1.
  static std::shared_ptr<const TimeBase> Uniform(double t0, double dt, std::size_t n);
  /// Given times (checked by the caller to increase); `interval` detected.
  static std::shared_ptr<const TimeBase> Of(std::vector<double> times);
  TimeRange Range() const { return {times.front(), times.back()}; }
};

/// A sampled signal in the SI unit of its quantity.
struct Channel {
  /// The name criteria and plots use, crashreel's convention without a unit suffix
  /// (`head_ax`, `lumbar_fz`, `lap_belt`, ...), or the source's own name when it has no
  /// crashreel meaning.
  std::string name;
  /// ISO/TS 13499 channel code (16 characters) when known, e.g. "11HEAD0000H3ACXA"; empty
  /// otherwise. It says what the channel measures (object, position, location, dimension,
  /// direction, filter class) for readers that pick channels by meaning.
  std::string code;
  std::string description;  ///< free text from the source ("Head CG X acceleration")
  Quantity quantity = Quantity::kDimensionless;
  std::string unit_of_origin;  ///< the unit the source wrote ("g", "lbf", "mps2")
  /// SAE J211 channel frequency class already applied at the source (60, 180, 600, 1000);
  /// 0 when unfiltered or unknown, -1 when prefiltered by an unknown filter.
  int cfc = 0;
  std::string source;  ///< file (and column or channel number) it came from, for messages
  std::shared_ptr<const TimeBase> time;
  std::vector<double> values;  ///< SI; NaN marks a missing sample

  std::span<const double> times() const { return time->times; }
  /// Values converted to `unit` (which must be of this channel's quantity).
  std::vector<double> In(std::string_view unit) const;
};

/// A named 3-D trajectory (metres, in `frame`); a sample with a NaN coordinate is a gap.
/// Positions of a point track: a std::vector, whose memory a reader of many long tracks may take
/// from one BulkArena.
using PointPositions = std::vector<Eigen::Vector3d, BulkAllocator<Eigen::Vector3d>>;

struct PointTrack {
  std::string name;
  std::string source;
  std::shared_ptr<const TimeBase> time;
  PointPositions positions;

  bool Valid(std::size_t k) const { return positions[k].allFinite(); }
  /// Position at t, linear between valid neighbouring samples; nullopt in a gap or outside the
  /// samples.
  std::optional<Eigen::Vector3d> Sample(double t) const;
};

/// A named instant or interval: "head_strike" (first contact to last contact), ...
struct Event {
  std::string name;
  double time = 0;                               ///< s
  std::optional<double> end;                     ///< s, for an interval
  std::string detail;                            ///< e.g. what the head struck
  std::optional<double> value;                   ///< SI, e.g. the impact speed
  Quantity quantity = Quantity::kDimensionless;  ///< of `value`
};

/// The frame a run's point tracks are given in.
enum class PointFrame { kSled, kGround };

struct Run {
  std::string title;
  std::string source;                ///< the file or folder it was read from
  PoseTrack poses;                   ///< occupant segments, sled frame
  std::optional<SegmentTrack> sled;  ///< the sled frame in the ground frame
  std::vector<Channel> channels;
  std::vector<PointTrack> points;
  PointFrame point_frame = PointFrame::kSled;
  std::vector<Event> events;
  /// Things the reader noticed and the user should see (one line each).
  std::vector<std::string> warnings;

  const Channel* FindChannel(std::string_view name) const;
  const PointTrack* FindPoint(std::string_view name) const;
  const Event* FindEvent(std::string_view name) const;
  /// The time every occupant segment has poses for, else the union of the channels' ranges.
  std::optional<TimeRange> Range() const;
};

}  // namespace crashreel
