#pragma once
// PREFIX_views.bin: the hit directions of a map's voxels (RadarMap::hit_views), which the .ot
// file cannot hold, so that `--resume PREFIX.ot` judges misses exactly as the run that saved it.
//
// Layout (little-endian): the line "omni-hit-views 1\n", float64 resolution_m, uint64 count,
// then per voxel: 3 x uint16 OcTreeKey, uint8 n (1 .. RadarMap::kMaxHitViews), n x 3 float32
// unit directions in the world frame.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

#include "octo_server/map/radar_map.hpp"

namespace omni {

// A views file that cannot be read; what() names the file and the byte offset.
class HitViewsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The bytes of `map`'s hit directions.
std::string hit_views_bytes(const RadarMap& map);

// Adds the hit directions in `bytes` (from hit_views_bytes) to `map`. `name` (the file) is used
// in errors. Throws HitViewsError on a bad header, another resolution, a truncated record, a
// count of directions outside 1 .. kMaxHitViews or a direction that is not unit length; the map
// is unchanged then.
void load_hit_views(std::string_view bytes, const std::string& name, RadarMap& map);

// PREFIX_views.bin beside PREFIX.ot.
std::string hit_views_path_for_ot(const std::string& ot_path);

}  // namespace omni
