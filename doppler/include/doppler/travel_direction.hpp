#pragma once
// The radar's direction of travel for a fit window, averaged over a longer stretch of its path
// in the radar's own frame.
//
// A fit window's chord (0.1 m) carries the odometry's sideways jitter: at 5 mm/sqrt(m) that is
// 0.9 deg of noise in every detection's travel direction, 3 cm at 2 m abeam. Over L metres the
// noise is sigma / sqrt(L). The path is summed step by step in the radar's frame, so a steady arc
// (a diff-drive turning at a constant rate, the radar on its lever arm) keeps one direction in
// that frame, like a straight line: only a change of the turn rate within the span bends it.

#include <deque>
#include <optional>

#include "radar_io/core/types.hpp"

namespace omni {

class TravelDirection {
 public:
  // `span_m`: the radar travel over which the direction is averaged (> 0; throws otherwise).
  explicit TravelDirection(double span_m);

  // Adds the pose of the next line the radar moved to (mileage non-decreasing).
  void push(double mileage_m, const Vec3& p_world_radar, const Eigen::Quaterniond& q_world_radar);

  // The unit world direction of travel of a radar with orientation q_world_radar: the path
  // from min(from_mileage_m, newest - span) to the newest pose (as far back as the kept poses
  // reach: one span), its steps turned into the radar's frame at their middle, summed, and turned
  // into the world by q_world_radar. Unset before the radar has moved.
  std::optional<Vec3> direction(double from_mileage_m, const Eigen::Quaterniond& q_world_radar) const;

  double span_m() const { return span_m_; }

 private:
  struct Pose {
    double mileage_m;
    Vec3 p_world_radar;
    Eigen::Quaterniond q_world_radar;
  };
  double span_m_;
  std::deque<Pose> poses_;
};

}  // namespace omni
