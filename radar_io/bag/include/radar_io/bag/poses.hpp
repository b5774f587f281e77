#pragma once
// The robot's poses in a recording (REP 105, docs/frames-and-signs.md#frames): map -> odom from the
// SLAM correction, odom -> base from odometry, base -> radar from the configured mount, each
// track interpolated at a sweep's stamp.

#include <optional>

#include "radar_io/core/types.hpp"
#include "radar_io/pose/track.hpp"

namespace omni {

class BagPoses {
 public:
  explicit BagPoses(const Iso3& T_base_radar) : T_base_radar_(T_base_radar) {}

  PoseTrack& odometry() { return odom_base_; }
  PoseTrack& map_odom() { return map_odom_; }
  const PoseTrack& odometry() const { return odom_base_; }
  const PoseTrack& map_odom() const { return map_odom_; }

  // T_map_base at t_s: map -> odom interpolated (held before its first and after its last
  // sample; identity when there is none) times odom -> base interpolated; std::nullopt when
  // t_s lies outside the odometry's samples (no extrapolation).
  std::optional<Iso3> T_map_base(double t_s) const;

  // T_map_base(t_s) * T_base_radar.
  std::optional<Iso3> T_map_radar(double t_s) const;

  // Forgets samples no query at or after t_s needs (both tracks).
  void forget_before(double t_s);

 private:
  Iso3 T_base_radar_;
  PoseTrack odom_base_;
  PoseTrack map_odom_;
};

}  // namespace omni
