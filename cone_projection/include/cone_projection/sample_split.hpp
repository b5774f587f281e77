#pragma once
// Sample splitting (thesis 4.7.3): a mapped point's evidence is split over the four nearest
// voxel centres in the xy plane with bilinear distance weights.

#include <array>

#include "radar_io/core/types.hpp"

namespace omni {

struct WeightedPoint {
  Vec3 p_world;   // a voxel centre (x, y) at the point's z
  double weight;  // in [0, 1]; the four weights sum to 1
};

// Voxel centres lie at (i + 0.5) * resolution_m (OctoMap's grid). The nearer a centre, the
// larger its weight; weights are bilinear, so their weighted mean is the point itself.
// (Eq. 4.9-4.11 of the thesis give the floor pixel the weight of the ceiling distance; this is
// the distance-correct assignment.) Degenerate cases (point on a centre line) give zero weights.
std::array<WeightedPoint, 4> split_sample_xy(const Vec3& p_world, double resolution_m);

}  // namespace omni
