#pragma once
// The radar map against the lidar SLAM's map of the same run (a thesis bag's /map; thesis
// figure 5.2e): the lidar map as a trinary slice, where the radar's occupied cells fall on it,
// and the files PREFIX_lidar.pgm/.yaml and PREFIX_overlay.png.
//
// A lidar cell (nav_msgs/OccupancyGrid value 0..100, -1 unknown) is occupied at or above
// 100 * map.slice_occupied_thresh, free at or below 100 * map.slice_free_thresh, unknown
// otherwise: nav2 map_saver's rule, with the thresholds the radar slice is exported with.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "octo_server/map/options.hpp"
#include "octo_server/map/slice.hpp"
#include "radar_io/core/occupancy_grid.hpp"

namespace omni {

enum class LidarCell { Unknown, Free, Occupied };

// Class of the lidar cell holding world point p_xy (Unknown outside the grid). Throws
// std::invalid_argument for a grid whose size, resolution or origin does not add up.
LidarCell lidar_cell_at(const OccupancyGrid& lidar, const Vec2& p_xy, const MapOptions& options);

struct LidarComparison {
  SliceGrid lidar;             // the lidar map in the world frame, axis-aligned, its resolution
  long radar_occupied = 0;     // occupied cells of the radar slice
  long on_lidar_occupied = 0;  // ... whose centre lies in a lidar occupied cell
  long on_lidar_free = 0;      // ... in a lidar free cell
  long on_lidar_unknown = 0;   // ... in an unknown lidar cell or outside the lidar map

  // {"radar_occupied_cells", "on_lidar_occupied", "on_lidar_free", "on_lidar_unknown",
  //  "lidar": {"resolution_m", "width", "height", "occupied_cells", "free_cells"}}
  nlohmann::json to_json() const;
};

// Compares the radar slice with the lidar map. A rotated lidar grid (origin yaw != 0) is resampled
// onto an axis-aligned grid of its resolution (nearest cell). Throws std::invalid_argument for a
// malformed lidar grid.
LidarComparison compare_with_lidar(const SliceGrid& radar, const OccupancyGrid& lidar, const MapOptions& options);

// The overlay PNG: the lidar map in greys (free white, occupied dark, unknown mid grey) with the
// radar's occupied cells in red on top, at the finer of the two resolutions over both grids'
// extent (coarsened to at most 4096 pixels a side), row 0 = highest y. Written atomically;
// throws ExportError.
void write_overlay_png(const SliceGrid& radar, const SliceGrid& lidar, const std::filesystem::path& path);

// Writes PREFIX_lidar.pgm + PREFIX_lidar.yaml (as the radar slice is exported) and
// PREFIX_overlay.png.
void export_lidar_comparison(const LidarComparison& comparison, const SliceGrid& radar, const MapOptions& options,
                             const std::string& prefix);

}  // namespace omni
