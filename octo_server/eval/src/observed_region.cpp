#include "observed_region.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "nearest_points.hpp"

namespace omni {

ObservedRegion::ObservedRegion(const std::vector<Iso3>& radar_path, double max_range_m, double fov_azimuth_deg)
    : max_range_m_(max_range_m),
      cos_fov_(std::cos(std::clamp(fov_azimuth_deg, 0.0, 180.0) * std::numbers::pi / 180.0)) {
  for (const Iso3& T : radar_path) {
    const Vec2 boresight = T.linear().col(0).head<2>();
    if (boresight.norm() < 1e-9) continue;
    const Vec2 position = T.translation().head<2>();
    const auto bx = static_cast<long>(std::floor(position.x() / max_range_m_));
    const auto by = static_cast<long>(std::floor(position.y() / max_range_m_));
    buckets_[pack_index(bx, by)].push_back({position, boresight.normalized()});
  }
}

bool ObservedRegion::contains(const Vec2& p) const {
  const auto bx = static_cast<long>(std::floor(p.x() / max_range_m_));
  const auto by = static_cast<long>(std::floor(p.y() / max_range_m_));
  for (long dy = -1; dy <= 1; ++dy) {
    for (long dx = -1; dx <= 1; ++dx) {
      const auto it = buckets_.find(pack_index(bx + dx, by + dy));
      if (it == buckets_.end()) continue;
      for (const Pose& pose : it->second) {
        const Vec2 d = p - pose.position;
        const double range = d.norm();
        if (range <= max_range_m_ && d.dot(pose.boresight) >= range * cos_fov_) return true;
      }
    }
  }
  return false;
}

}  // namespace omni
