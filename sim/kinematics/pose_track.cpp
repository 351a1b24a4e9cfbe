#include "sim/kinematics/pose_track.hpp"

#include <algorithm>

#include "sim/kinematics/error.hpp"

namespace crashreel {

Pose SegmentTrack::Sample(double t) const {
  CRASHREEL_ASSERT(!times.empty() && times.size() == poses.size());
  if (t <= times.front()) return poses.front();
  if (t >= times.back()) return poses.back();
  const auto upper = std::upper_bound(times.begin(), times.end(), t);
  const std::size_t i = static_cast<std::size_t>(upper - times.begin());
  const double t0 = times[i - 1], t1 = times[i];
  return Interpolate(poses[i - 1], poses[i], (t - t0) / (t1 - t0));
}

const SegmentTrack* PoseTrack::Find(const std::string& name) const {
  const auto it = segments.find(name);
  return it == segments.end() ? nullptr : &it->second;
}

TimeRange PoseTrack::CommonRange() const {
  CRASHREEL_ASSERT(!segments.empty());
  TimeRange r{-1e300, 1e300};
  for (const auto& [name, track] : segments) {
    r.start = std::max(r.start, track.times.front());
    r.end = std::min(r.end, track.times.back());
  }
  return r;
}

std::size_t PoseTrack::SampleCount() const {
  std::size_t n = 0;
  for (const auto& [name, track] : segments) n = std::max(n, track.times.size());
  return n;
}

}  // namespace crashreel
