#include "octo_server/eval/lidar_compare.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "octo_server/export/exports.hpp"

namespace omni {

namespace {

void check_grid(const OccupancyGrid& g) {
  if (!(g.resolution_m > 0.0) || !std::isfinite(g.resolution_m) || g.width <= 0 || g.height <= 0 ||
      g.cells.size() != static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height) ||
      !std::isfinite(g.origin_x_m) || !std::isfinite(g.origin_y_m) || !std::isfinite(g.origin_yaw_rad))
    throw std::invalid_argument("lidar map: size, resolution or origin does not add up (" + std::to_string(g.width) +
                                " x " + std::to_string(g.height) + " cells, " + std::to_string(g.cells.size()) +
                                " values)");
}

int8_t slice_value(LidarCell c) {
  switch (c) {
    case LidarCell::Occupied:
      return SliceGrid::kOccupied;
    case LidarCell::Free:
      return SliceGrid::kFree;
    case LidarCell::Unknown:
      break;
  }
  return SliceGrid::kUnknown;
}

}  // namespace

LidarCell lidar_cell_at(const OccupancyGrid& lidar, const Vec2& p_xy, const MapOptions& options) {
  check_grid(lidar);
  // World -> grid frame: rotate by -yaw about the origin.
  const double c = std::cos(lidar.origin_yaw_rad), s = std::sin(lidar.origin_yaw_rad);
  const double dx = p_xy.x() - lidar.origin_x_m, dy = p_xy.y() - lidar.origin_y_m;
  const double gx = (c * dx + s * dy) / lidar.resolution_m, gy = (-s * dx + c * dy) / lidar.resolution_m;
  if (!(gx >= 0.0 && gy >= 0.0 && gx < lidar.width && gy < lidar.height)) return LidarCell::Unknown;
  const int v = lidar.cells[static_cast<std::size_t>(std::floor(gy)) * static_cast<std::size_t>(lidar.width) +
                            static_cast<std::size_t>(std::floor(gx))];
  if (v < 0) return LidarCell::Unknown;
  if (v >= 100.0 * options.slice_occupied_thresh) return LidarCell::Occupied;
  if (v <= 100.0 * options.slice_free_thresh) return LidarCell::Free;
  return LidarCell::Unknown;
}

LidarComparison compare_with_lidar(const SliceGrid& radar, const OccupancyGrid& lidar, const MapOptions& options) {
  check_grid(lidar);
  LidarComparison out;
  // Axis-aligned cover of the (possibly rotated) lidar grid, cells of its resolution.
  const double res = lidar.resolution_m;
  const double c = std::cos(lidar.origin_yaw_rad), s = std::sin(lidar.origin_yaw_rad);
  const double w = lidar.width * res, h = lidar.height * res;
  double x_min = lidar.origin_x_m, x_max = x_min, y_min = lidar.origin_y_m, y_max = y_min;
  for (const auto& [u, v] : {std::pair{w, 0.0}, std::pair{0.0, h}, std::pair{w, h}}) {
    const double x = lidar.origin_x_m + c * u - s * v, y = lidar.origin_y_m + s * u + c * v;
    x_min = std::min(x_min, x), x_max = std::max(x_max, x), y_min = std::min(y_min, y), y_max = std::max(y_max, y);
  }
  SliceGrid& g = out.lidar;
  g.resolution_m = res;
  g.origin_x_m = x_min;
  g.origin_y_m = y_min;
  g.width = std::max(1, static_cast<int>(std::lround((x_max - x_min) / res)));
  g.height = std::max(1, static_cast<int>(std::lround((y_max - y_min) / res)));
  g.cells.resize(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height));
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix)
      g.cells[static_cast<std::size_t>(iy) * g.width + ix] =
          slice_value(lidar_cell_at(lidar, g.center(ix, iy), options));

  for (int iy = 0; iy < radar.height; ++iy)
    for (int ix = 0; ix < radar.width; ++ix) {
      if (radar.at(ix, iy) != SliceGrid::kOccupied) continue;
      ++out.radar_occupied;
      switch (lidar_cell_at(lidar, radar.center(ix, iy), options)) {
        case LidarCell::Occupied:
          ++out.on_lidar_occupied;
          break;
        case LidarCell::Free:
          ++out.on_lidar_free;
          break;
        case LidarCell::Unknown:
          ++out.on_lidar_unknown;
          break;
      }
    }
  return out;
}

nlohmann::json LidarComparison::to_json() const {
  const long occupied = std::count(lidar.cells.begin(), lidar.cells.end(), SliceGrid::kOccupied);
  const long free = std::count(lidar.cells.begin(), lidar.cells.end(), SliceGrid::kFree);
  return {{"radar_occupied_cells", radar_occupied},
          {"on_lidar_occupied", on_lidar_occupied},
          {"on_lidar_free", on_lidar_free},
          {"on_lidar_unknown", on_lidar_unknown},
          {"lidar",
           {{"resolution_m", lidar.resolution_m},
            {"width", lidar.width},
            {"height", lidar.height},
            {"occupied_cells", occupied},
            {"free_cells", free}}}};
}

void export_lidar_comparison(const LidarComparison& comparison, const SliceGrid& radar, const MapOptions& options,
                             const std::string& prefix) {
  export_slice(comparison.lidar, prefix + "_lidar.pgm", prefix + "_lidar.yaml", options);
  write_overlay_png(radar, comparison.lidar, prefix + "_overlay.png");
}

}  // namespace omni
