#pragma once
// The part of the world the radar looked at along its path (private to octo_server's quality
// evaluation).

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "radar_io/core/types.hpp"

namespace omni {

class ObservedRegion {
 public:
  // Poses T_world_radar; a pose observes xy points within max_range_m of its position and within
  // +-fov_azimuth_deg of its boresight (+x axis projected to xy; poses looking straight up or
  // down observe nothing). fov_azimuth_deg >= 180 means all around.
  ObservedRegion(const std::vector<Iso3>& radar_path, double max_range_m, double fov_azimuth_deg);

  // True if some pose observes p.
  bool contains(const Vec2& p) const;

 private:
  struct Pose {
    Vec2 position;
    Vec2 boresight;  // unit
  };
  double max_range_m_;
  double cos_fov_;
  std::unordered_map<std::int64_t, std::vector<Pose>> buckets_;  // buckets of max_range_m
};

}  // namespace omni
