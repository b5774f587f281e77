#pragma once
// Time-stamped poses of one frame in another, interpolated between samples: translation
// linearly, rotation by spherical linear interpolation (slerp). Odometry (odom -> base) and the
// SLAM correction (map -> odom) of a recording are each one track.

#include <cstddef>
#include <deque>
#include <optional>

#include "radar_io/core/types.hpp"

namespace omni {

struct StampedPose {
  double stamp_s = 0.0;
  Iso3 T = Iso3::Identity();
};

// The pose a fraction u in [0, 1] of the way from a to b: lerp of the translations, slerp of the
// rotations (the shorter way round). u = 0 returns a and u = 1 returns b exactly.
Iso3 interpolate_pose(const Iso3& a, const Iso3& b, double u);

class PoseTrack {
 public:
  // Appends a pose stamped strictly after the last one; returns false (and keeps nothing)
  // otherwise, or for a non-finite stamp.
  bool push(double stamp_s, const Iso3& T);

  bool empty() const { return poses_.empty(); }
  std::size_t size() const { return poses_.size(); }
  // Stamps of the first and last sample kept. Preconditions: !empty().
  double first_stamp_s() const { return poses_.front().stamp_s; }
  double last_stamp_s() const { return poses_.back().stamp_s; }

  // Pose at t_s, interpolated between the samples around it (a sample's own pose at its stamp);
  // std::nullopt before the first or after the last sample.
  std::optional<Iso3> at(double t_s) const;

  // Like at(), but holds the first pose before the first sample and the last pose after the
  // last one; identity when the track is empty.
  Iso3 at_or_hold(double t_s) const;

  // Forgets the samples that no query at a time >= t_s needs (keeps the last sample at or before
  // t_s and everything after it), so a streaming reader's memory stays bounded.
  void forget_before(double t_s);

 private:
  std::deque<StampedPose> poses_;
};

}  // namespace omni
