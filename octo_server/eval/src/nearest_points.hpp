#pragma once
// Nearest-neighbour distances among 2D points through a uniform bucket grid (private to
// octo_server's quality evaluation).

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "radar_io/core/types.hpp"

namespace omni {

// Integer lattice index packed into one hashable value.
std::int64_t pack_index(long ix, long iy);

class NearestPoints {
 public:
  // Indexes points in square buckets of bucket_m (> 0).
  NearestPoints(const std::vector<Vec2>& points, double bucket_m);

  bool empty() const { return buckets_.empty(); }
  // Euclidean distance from p to the nearest indexed point; +infinity when empty.
  double distance(const Vec2& p) const;

 private:
  double bucket_m_;
  std::size_t n_points_ = 0;
  long bx_min_ = 0, bx_max_ = -1, by_min_ = 0, by_max_ = -1;
  std::unordered_map<std::int64_t, std::vector<Vec2>> buckets_;
};

}  // namespace omni
