// PREFIX_overlay.png (octo_server/eval/lidar_compare.hpp): a palette PNG written with Debian's libpng.

#include <png.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include "octo_server/eval/lidar_compare.hpp"
#include "octo_server/export/atomic_file.hpp"

namespace omni {

namespace {

constexpr int kMaxSide = 4096;

// Palette indices and colours.
enum Colour : png_byte { kUnknown, kFree, kLidarOccupied, kRadarOccupied, kColours };
constexpr png_color kPalette[kColours] = {{205, 205, 205}, {254, 254, 254}, {60, 60, 60}, {220, 30, 30}};

void write_png(const std::filesystem::path& path, int width, int height, const std::vector<png_byte>& pixels) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!file) throw ExportError(path.string() + ": cannot create");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw ExportError(path.string() + ": libpng cannot start");
  }
  if (setjmp(png_jmpbuf(png))) {  // libpng reports its errors by longjmp
    png_destroy_write_struct(&png, &info);
    throw ExportError(path.string() + ": libpng failed to write");
  }
  png_init_io(png, file.get());
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_PALETTE,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_PLTE(png, info, kPalette, kColours);
  png_write_info(png, info);
  for (int row = 0; row < height; ++row)
    png_write_row(png, pixels.data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(width));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(file.get()) != 0) throw ExportError(path.string() + ": write failed");
}

}  // namespace

void write_overlay_png(const SliceGrid& radar, const SliceGrid& lidar, const std::filesystem::path& path) {
  // Extent of both grids and the finer resolution, coarsened to the size limit.
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0, res = x0;
  for (const SliceGrid* g : {&radar, &lidar}) {
    if (g->empty()) continue;
    x0 = std::min(x0, g->origin_x_m), y0 = std::min(y0, g->origin_y_m);
    x1 = std::max(x1, g->origin_x_m + g->width * g->resolution_m);
    y1 = std::max(y1, g->origin_y_m + g->height * g->resolution_m);
    res = std::min(res, g->resolution_m);
  }
  if (!std::isfinite(res)) x0 = y0 = 0.0, x1 = y1 = res = 1.0;  // both empty: one unknown pixel
  res = std::max(res, std::max(x1 - x0, y1 - y0) / kMaxSide);
  const int width = std::max(1, static_cast<int>(std::ceil((x1 - x0) / res - 1e-9)));
  const int height = std::max(1, static_cast<int>(std::ceil((y1 - y0) / res - 1e-9)));

  auto cell_of = [](const SliceGrid& g, double x, double y) {
    if (g.empty()) return SliceGrid::kUnknown;
    return g.at(static_cast<int>(std::floor((x - g.origin_x_m) / g.resolution_m)),
                static_cast<int>(std::floor((y - g.origin_y_m) / g.resolution_m)));
  };
  std::vector<png_byte> pixels(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), kUnknown);
  for (int row = 0; row < height; ++row) {
    const double y = y1 - (row + 0.5) * res;  // row 0 = highest y
    for (int col = 0; col < width; ++col) {
      const double x = x0 + (col + 0.5) * res;
      png_byte& p = pixels[static_cast<std::size_t>(row) * width + col];
      const int8_t l = cell_of(lidar, x, y);
      p = l == SliceGrid::kOccupied ? kLidarOccupied : l == SliceGrid::kFree ? kFree : kUnknown;
      if (cell_of(radar, x, y) == SliceGrid::kOccupied) p = kRadarOccupied;
    }
  }
  // Radar cells smaller than a (coarsened) pixel still show: paint each one's centre pixel.
  for (int iy = 0; iy < radar.height; ++iy)
    for (int ix = 0; ix < radar.width; ++ix) {
      if (radar.at(ix, iy) != SliceGrid::kOccupied) continue;
      const Vec2 c = radar.center(ix, iy);
      const int col = std::clamp(static_cast<int>((c.x() - x0) / res), 0, width - 1);
      const int row = std::clamp(static_cast<int>((y1 - c.y()) / res), 0, height - 1);
      pixels[static_cast<std::size_t>(row) * width + col] = kRadarOccupied;
    }
  write_file_atomically(path, [&](const std::filesystem::path& tmp) { write_png(tmp, width, height, pixels); });
}

}  // namespace omni
