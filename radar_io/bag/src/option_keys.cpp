#include "radar_io/bag/option_keys.hpp"

#include <string>

#include "radar_io/core/option_key_builders.hpp"
#include "radar_io/core/option_rules.hpp"

namespace omni {

const OptionKeys<BagOptions>& bag_option_keys() {
  static const OptionKeys<BagOptions> table = {
      keys::text<BagOptions>("radar_topic", OMNI_KEY_FIELD(radar_topic),
                             "bags: topic of the omniradar/RadarEcho messages (read and --record)"),
      keys::text<BagOptions>("odom_topic", OMNI_KEY_FIELD(odom_topic),
                             "bags: topic of the nav_msgs/Odometry (odom -> base_footprint)"),
      keys::text<BagOptions>("tf_topic", OMNI_KEY_FIELD(tf_topic),
                             "bags: topic of the tf2_msgs/TFMessage carrying the map -> odom correction"),
      keys::text<BagOptions>("map_topic", OMNI_KEY_FIELD(map_topic),
                             "bags: topic of the lidar map (nav_msgs/OccupancyGrid) compared with the radar map"),
      keys::text<BagOptions>("map_frame", OMNI_KEY_FIELD(map_frame),
                             "bags: parent frame of the correction in /tf (the world frame)"),
      keys::text<BagOptions>("odom_frame", OMNI_KEY_FIELD(odom_frame),
                             "bags: odometry frame: child of the correction, parent of the odometry"),
      keys::number<BagOptions>("odom_duplicate_window_s", OMNI_KEY_FIELD(odom_duplicate_window_s),
                               key_range::closed(0, 1),
                               "bags: odometry repeating the previous pose within this time is dropped (s)"),
  };
  return table;
}

const OptionRules<BagOptions>& bag_option_rules() {
  static const OptionRules<BagOptions> rules = {};
  return rules;
}

void validate(const BagOptions& options) {
  keys::check_options(options, bag_option_keys(), bag_option_rules(), "bag.");
}

}  // namespace omni
