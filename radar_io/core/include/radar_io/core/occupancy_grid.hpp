#pragma once
// A 2D occupancy grid from another sensor (the lidar SLAM's nav_msgs/OccupancyGrid of a thesis
// bag), as plain values: the reference the radar map is compared with.

#include <cstdint>
#include <string>
#include <vector>

namespace omni {

struct OccupancyGrid {
  double stamp_s = 0.0;
  std::string frame_id;       // normally the map frame
  double resolution_m = 0.0;  // cell edge
  int width = 0;              // cells along the grid's x
  int height = 0;             // cells along the grid's y
  double origin_x_m = 0.0;    // pose of cell (0, 0)'s outer corner in frame_id
  double origin_y_m = 0.0;
  double origin_yaw_rad = 0.0;     // rotation of the grid's axes about +z
  std::vector<std::int8_t> cells;  // row-major from (0, 0): -1 unknown, 0 free .. 100 occupied
};

}  // namespace omni
