#include "octo_server/viewer/map_views.hpp"

#include <png.h>

#include <bit>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "octo_server/export/exports.hpp"

namespace omni {
namespace {

static_assert(std::endian::native == std::endian::little, "voxel_bytes writes the host's float32 as little-endian");

unsigned char grey_of(int8_t cell) {
  if (cell == SliceGrid::kOccupied) return kPgmOccupied;
  if (cell == SliceGrid::kFree) return kPgmFree;
  return kPgmUnknown;
}

void append_png(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}

// Encodes width x height 8-bit grey pixels (row 0 first) as a PNG.
std::string encode_grey_png(const std::vector<png_byte>& pixels, png_uint_32 width, png_uint_32 height) {
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("slice.png: libpng could not start");
  }
  if (setjmp(png_jmpbuf(png))) {  // libpng reports its errors by longjmp
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("slice.png: libpng failed to encode the slice");
  }
  png_set_write_fn(png, &out, append_png, nullptr);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (png_uint_32 row = 0; row < height; ++row) png_write_row(png, pixels.data() + std::size_t{row} * width);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace

std::string slice_png_bytes(const SliceGrid& grid) {
  const int width = grid.empty() ? 1 : grid.width, height = grid.empty() ? 1 : grid.height;
  std::vector<png_byte> pixels(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), kPgmUnknown);
  if (!grid.empty()) {
    for (int row = 0; row < height; ++row)  // image row 0 = highest y
      for (int ix = 0; ix < width; ++ix)
        pixels[static_cast<std::size_t>(row) * width + ix] = grey_of(grid.at(ix, height - 1 - row));
  }
  return encode_grey_png(pixels, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height));
}

std::string voxel_bytes(const RadarMap& map) {
  const octomap::OcTree& tree = map.tree();
  std::string out;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    for_each_finest_key(tree, it, [&](const octomap::OcTreeKey& k) {
      const float v[kVoxelFloats] = {
          static_cast<float>(tree.keyToCoord(k[0])), static_cast<float>(tree.keyToCoord(k[1])),
          static_cast<float>(tree.keyToCoord(k[2])), static_cast<float>(map.intensity_at(k))};
      out.append(reinterpret_cast<const char*>(v), sizeof v);
    });
  }
  return out;
}

}  // namespace omni
