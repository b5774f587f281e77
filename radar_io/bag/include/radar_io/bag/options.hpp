#pragma once
// Topic and frame names of ROS bags (configuration section `bag`), defaults as in the thesis's
// recordings (docs/data-formats.md#bag-layout), plus the odometry de-duplication window.

#include <string>

namespace omni {

struct BagOptions {
  std::string radar_topic = "/omniradar_node/radar_raw";  // omniradar/RadarEcho
  std::string odom_topic = "/odom";                       // nav_msgs/Odometry, odom -> base
  std::string tf_topic = "/tf";                           // tf2_msgs/TFMessage with map -> odom
  std::string map_topic = "/map";                         // nav_msgs/OccupancyGrid (lidar map)
  std::string map_frame = "map";                          // parent of the SLAM correction
  std::string odom_frame = "odom";                        // child of the SLAM correction
  // An odometry message with the same pose as the previous one and a stamp at most this far
  // from it is a repeat (the Kobuki driver's) and is dropped before interpolation.
  double odom_duplicate_window_s = 0.005;
};

}  // namespace omni
