// The radar slice against a lidar map: cell classes, rotated grids, the counts, the overlay PNG
// read back with libpng.

#include <gtest/gtest.h>
#include <png.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "octo_server/eval/lidar_compare.hpp"
#include "support/bag_test_support.hpp"

namespace omni {
namespace {

OccupancyGrid grid(int width, int height, double res, std::vector<std::int8_t> cells, double yaw_rad = 0.0) {
  OccupancyGrid g;
  g.frame_id = "map";
  g.width = width;
  g.height = height;
  g.resolution_m = res;
  g.origin_yaw_rad = yaw_rad;
  g.cells = std::move(cells);
  return g;
}

SliceGrid slice(int width, int height, double res, double x0, double y0) {
  SliceGrid s;
  s.resolution_m = res;
  s.origin_x_m = x0;
  s.origin_y_m = y0;
  s.width = width;
  s.height = height;
  s.cells.assign(static_cast<std::size_t>(width * height), SliceGrid::kUnknown);
  return s;
}

TEST(LidarCell, ClassesFollowTheSliceThresholds) {
  const MapOptions options;  // occupied >= 65, free <= 19.6
  const OccupancyGrid g = grid(5, 1, 1.0, {100, 65, 64, 19, -1});
  EXPECT_EQ(lidar_cell_at(g, {0.5, 0.5}, options), LidarCell::Occupied);
  EXPECT_EQ(lidar_cell_at(g, {1.5, 0.5}, options), LidarCell::Occupied);
  EXPECT_EQ(lidar_cell_at(g, {2.5, 0.5}, options), LidarCell::Unknown);
  EXPECT_EQ(lidar_cell_at(g, {3.5, 0.5}, options), LidarCell::Free);
  EXPECT_EQ(lidar_cell_at(g, {4.5, 0.5}, options), LidarCell::Unknown);
  EXPECT_EQ(lidar_cell_at(g, {5.5, 0.5}, options), LidarCell::Unknown);  // outside
  EXPECT_EQ(lidar_cell_at(g, {0.5, -0.1}, options), LidarCell::Unknown);
  EXPECT_THROW(lidar_cell_at(grid(2, 2, 1.0, {0, 0, 0}), {0.5, 0.5}, options), std::invalid_argument);
}

TEST(LidarCell, RotatedGridIsReadInItsOwnAxes) {
  // Yaw 90 deg: the grid's +x runs along world +y, its +y along world -x.
  const OccupancyGrid g = grid(2, 1, 1.0, {100, 0}, M_PI / 2);
  const MapOptions options;
  EXPECT_EQ(lidar_cell_at(g, {-0.5, 0.5}, options), LidarCell::Occupied);
  EXPECT_EQ(lidar_cell_at(g, {-0.5, 1.5}, options), LidarCell::Free);
  EXPECT_EQ(lidar_cell_at(g, {0.5, 0.5}, options), LidarCell::Unknown);
  const LidarComparison c = compare_with_lidar(slice(0, 0, 0.5, 0, 0), g, options);
  EXPECT_EQ(c.lidar.width, 1);  // resampled axis-aligned: 1 x 2 cells
  EXPECT_EQ(c.lidar.height, 2);
  EXPECT_NEAR(c.lidar.origin_x_m, -1.0, 1e-12);
  EXPECT_EQ(c.lidar.at(0, 0), SliceGrid::kOccupied);
  EXPECT_EQ(c.lidar.at(0, 1), SliceGrid::kFree);
}

TEST(LidarComparison, CountsWhereTheRadarsOccupiedCellsFall) {
  // Lidar 4 x 1 cells of 0.1 m: occupied, free, unknown, free; radar cells of 0.05 m.
  const OccupancyGrid lidar = grid(4, 1, 0.1, {100, 0, -1, 0});
  SliceGrid radar = slice(10, 2, 0.05, 0.0, 0.0);
  auto occupy = [&](int ix, int iy) {
    radar.cells[static_cast<std::size_t>(iy * radar.width + ix)] = SliceGrid::kOccupied;
  };
  occupy(0, 0);                       // centre 0.025: lidar occupied
  occupy(1, 1);                       // 0.075: occupied
  occupy(2, 0);                       // 0.125: free
  occupy(5, 0);                       // 0.275: unknown
  occupy(9, 0);                       // 0.475: outside -> unknown
  radar.cells[3] = SliceGrid::kFree;  // only occupied radar cells count
  const LidarComparison c = compare_with_lidar(radar, lidar, MapOptions{});
  EXPECT_EQ(c.radar_occupied, 5);
  EXPECT_EQ(c.on_lidar_occupied, 2);
  EXPECT_EQ(c.on_lidar_free, 1);
  EXPECT_EQ(c.on_lidar_unknown, 2);
  const nlohmann::json j = c.to_json();
  EXPECT_EQ(j["on_lidar_occupied"], 2);
  EXPECT_EQ(j["lidar"]["occupied_cells"], 1);
  EXPECT_EQ(j["lidar"]["free_cells"], 2);
}

// Reads a palette PNG: width, height and the palette index of every pixel (row 0 first).
struct PaletteImage {
  int width = 0, height = 0;
  std::vector<png_byte> index;
  std::vector<png_color> palette;
};
PaletteImage read_png_file(std::FILE* f) {
  PaletteImage out;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {  // libpng's errors
    png_destroy_read_struct(&png, &info, nullptr);
    return PaletteImage{};
  }
  png_init_io(png, f);
  png_read_info(png, info);
  out.width = static_cast<int>(png_get_image_width(png, info));
  out.height = static_cast<int>(png_get_image_height(png, info));
  png_colorp colours = nullptr;
  int n = 0;
  if (png_get_color_type(png, info) == PNG_COLOR_TYPE_PALETTE && png_get_PLTE(png, info, &colours, &n))
    out.palette.assign(colours, colours + n);
  out.index.resize(static_cast<std::size_t>(out.width * out.height));
  for (int row = 0; row < out.height; ++row) png_read_row(png, out.index.data() + row * out.width, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return out;
}

PaletteImage read_png(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  return file ? read_png_file(file.get()) : PaletteImage{};
}

TEST(LidarOverlay, RadarCellsRedOverTheLidarGreys) {
  const OccupancyGrid lidar_grid = grid(4, 2, 0.1, {100, 0, -1, 0, 0, 0, 0, 0});  // 0.4 x 0.2 m
  SliceGrid radar = slice(2, 1, 0.05, 0.3, 0.1);                                  // 0.3-0.4 m x 0.1-0.15 m
  radar.cells[1] = SliceGrid::kOccupied;                                          // x 0.35-0.4, y 0.1-0.15
  const LidarComparison c = compare_with_lidar(radar, lidar_grid, MapOptions{});
  const std::string path = test::test_folder() + "/overlay.png";
  write_overlay_png(radar, c.lidar, path);
  const PaletteImage img = read_png(path);
  ASSERT_EQ(img.width, 8);   // 0.4 m at the finer 0.05 m
  ASSERT_EQ(img.height, 4);  // 0.2 m
  auto colour = [&](int col, int row) {
    return img.palette.at(img.index.at(static_cast<std::size_t>(row * img.width + col)));
  };
  // Row 0 is the highest y (0.15-0.2): lidar row 1, all free -> white.
  EXPECT_EQ(colour(0, 0).red, 254);
  // Bottom-left (x 0-0.05, y 0-0.05): lidar occupied -> dark.
  EXPECT_EQ(colour(0, 3).red, 60);
  // x 0.2-0.25, bottom: lidar unknown -> grey.
  EXPECT_EQ(colour(4, 3).red, 205);
  // The radar cell (x 0.35-0.4, y 0.1-0.15): column 7, row 1 -> red.
  EXPECT_EQ(colour(7, 1).red, 220);
  EXPECT_EQ(colour(7, 1).green, 30);
  EXPECT_EQ(colour(6, 1).red, 254);  // its unoccupied neighbour: lidar free
}

}  // namespace
}  // namespace omni
