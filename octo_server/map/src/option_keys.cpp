#include "octo_server/map/option_keys.hpp"

#include <string>

#include "radar_io/core/option_key_builders.hpp"
#include "radar_io/core/option_rules.hpp"

namespace omni {

const OptionKeys<MapOptions>& map_option_keys() {
  static const OptionKeys<MapOptions> table = {
      keys::number<MapOptions>("resolution_m", OMNI_KEY_FIELD(resolution_m), key_range::left_open(0.001, 1),
                               "voxel edge length (m)"),
      keys::number<MapOptions>("prob_hit", OMNI_KEY_FIELD(prob_hit), key_range::open(0.5, 1),
                               "occupancy probability of a hit"),
      keys::number<MapOptions>("prob_miss", OMNI_KEY_FIELD(prob_miss), key_range::open(0, 0.5),
                               "occupancy probability of a miss"),
      keys::number<MapOptions>("clamp_min", OMNI_KEY_FIELD(clamp_min), key_range::open(0, 1),
                               "lower clamping probability"),
      keys::number<MapOptions>("clamp_max", OMNI_KEY_FIELD(clamp_max), key_range::open(0, 1),
                               "upper clamping probability"),
      keys::number<MapOptions>("occupancy_thresh", OMNI_KEY_FIELD(occupancy_thresh), key_range::open(0, 1),
                               "a voxel above this probability is occupied"),
      keys::number<MapOptions>(
          "miss_view_cone_deg", OMNI_KEY_FIELD(miss_view_cone_deg), key_range::left_open(0, 180),
          "a miss lowers a hit voxel only from within this angle of a direction it was hit from (deg; 180 = always)"),
      keys::number<MapOptions>("slice_z_min_m", OMNI_KEY_FIELD(slice_z_min_m), key_range::any(),
                               "bottom of the 2D slice's z band, world frame (m)"),
      keys::number<MapOptions>("slice_z_max_m", OMNI_KEY_FIELD(slice_z_max_m), key_range::any(),
                               "top of the 2D slice's z band, world frame (m)"),
      keys::number<MapOptions>("slice_occupied_thresh", OMNI_KEY_FIELD(slice_occupied_thresh), key_range::open(0, 1),
                               "occupied_thresh written to the slice YAML"),
      keys::number<MapOptions>("slice_free_thresh", OMNI_KEY_FIELD(slice_free_thresh), key_range::open(0, 1),
                               "free_thresh written to the slice YAML"),
  };
  return table;
}

const OptionRules<MapOptions>& map_option_rules() {
  static const OptionRules<MapOptions> rules = {
      keys::ordered<MapOptions>("clamp_min", OMNI_KEY_FIELD(clamp_min), "<", "clamp_max", OMNI_KEY_FIELD(clamp_max)),
      keys::ordered<MapOptions>("clamp_min", OMNI_KEY_FIELD(clamp_min), "<", "occupancy_thresh",
                                OMNI_KEY_FIELD(occupancy_thresh)),
      keys::ordered<MapOptions>("occupancy_thresh", OMNI_KEY_FIELD(occupancy_thresh), "<", "clamp_max",
                                OMNI_KEY_FIELD(clamp_max)),
      keys::ordered<MapOptions>("slice_z_min_m", OMNI_KEY_FIELD(slice_z_min_m), "<", "slice_z_max_m",
                                OMNI_KEY_FIELD(slice_z_max_m)),
      keys::ordered<MapOptions>("slice_free_thresh", OMNI_KEY_FIELD(slice_free_thresh), "<", "slice_occupied_thresh",
                                OMNI_KEY_FIELD(slice_occupied_thresh)),
  };
  return rules;
}

void validate(const MapOptions& options) {
  keys::check_options(options, map_option_keys(), map_option_rules(), "map.");
}

}  // namespace omni
