#pragma once
/// @file
/// Pose tracks: per segment, poses sampled at strictly increasing times (seconds, metres).

#include <map>
#include <string>
#include <vector>

#include "sim/kinematics/pose.hpp"

namespace crashreel {

struct TimeRange {
  double start = 0;
  double end = 0;
  bool Contains(double t) const { return t >= start && t <= end; }
};

/// One segment's samples. Times strictly increase.
struct SegmentTrack {
  std::vector<double> times;
  std::vector<Pose> poses;

  TimeRange Range() const { return {times.front(), times.back()}; }
  /// Pose at time t: positions linear, rotations slerped between neighbouring samples; held
  /// constant outside the sampled range.
  Pose Sample(double t) const;
};

/// All segments of a run, in the order they first appear in the file.
struct PoseTrack {
  std::vector<std::string> order;
  std::map<std::string, SegmentTrack> segments;

  const SegmentTrack* Find(const std::string& name) const;
  /// The times every segment has data for (intersection of the segment ranges).
  TimeRange CommonRange() const;
  std::size_t SampleCount() const;
};

}  // namespace crashreel
