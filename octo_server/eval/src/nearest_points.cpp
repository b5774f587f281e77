#include "nearest_points.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace omni {

std::int64_t pack_index(long ix, long iy) {
  return static_cast<std::int64_t>((static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32) |
                                   static_cast<std::uint32_t>(iy));
}

NearestPoints::NearestPoints(const std::vector<Vec2>& points, double bucket_m) : bucket_m_(bucket_m) {
  bool first = true;
  for (const Vec2& p : points) {
    const auto bx = static_cast<long>(std::floor(p.x() / bucket_m_));
    const auto by = static_cast<long>(std::floor(p.y() / bucket_m_));
    buckets_[pack_index(bx, by)].push_back(p);
    ++n_points_;
    bx_min_ = first ? bx : std::min(bx_min_, bx);
    bx_max_ = first ? bx : std::max(bx_max_, bx);
    by_min_ = first ? by : std::min(by_min_, by);
    by_max_ = first ? by : std::max(by_max_, by);
    first = false;
  }
}

double NearestPoints::distance(const Vec2& p) const {
  double best = std::numeric_limits<double>::infinity();
  if (empty()) return best;
  const auto bx = static_cast<long>(std::floor(p.x() / bucket_m_));
  const auto by = static_cast<long>(std::floor(p.y() / bucket_m_));
  const long r_max =
      std::max({std::labs(bx - bx_min_), std::labs(bx - bx_max_), std::labs(by - by_min_), std::labs(by - by_max_)});
  for (long r = 0; r <= r_max; ++r) {
    if (static_cast<double>(2 * r + 1) * static_cast<double>(2 * r + 1) > static_cast<double>(n_points_)) {
      // The ring search would visit more buckets than there are points: scan them all instead.
      for (const auto& entry : buckets_) {
        for (const Vec2& q : entry.second) best = std::min(best, (q - p).norm());
      }
      return best;
    }
    for (long dy = -r; dy <= r; ++dy) {
      const long step = (dy == -r || dy == r) ? 1 : 2 * r;  // ring r only
      for (long dx = -r; dx <= r; dx += step) {
        const auto it = buckets_.find(pack_index(bx + dx, by + dy));
        if (it == buckets_.end()) continue;
        for (const Vec2& q : it->second) best = std::min(best, (q - p).norm());
      }
    }
    // Points outside the (2r+1)^2 block around p's bucket are farther than r buckets away.
    if (best <= static_cast<double>(r) * bucket_m_) break;
  }
  return best;
}

}  // namespace omni
