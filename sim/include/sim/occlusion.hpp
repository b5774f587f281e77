#pragma once
// Straight-line occlusion between the radar and a reflecting point.

#include <vector>

#include "sim/scene.hpp"

namespace omni {

// Product of the two-way transmission factors (sim/materials.hpp) of every object, other than
// `skip_index`, that the segment from_world -> to_world passes through: cylinders and bars
// whose disc it crosses, walls whose segment it crosses, in both cases only where the segment's
// height lies within [z_min_m, z_max_m]. Points never occlude. 1 when nothing is in the way,
// 0 when metal is.
double path_transmission(const std::vector<SceneObject>& objects, int skip_index, const Vec3& from_world,
                         const Vec3& to_world);

}  // namespace omni
