#pragma once
// Helpers of the figure tests: PNG decoding with libpng and colour classification.

#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "octo_server/figures/style.hpp"

namespace omni::test {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row 0 = top

  Rgb at(int x, int y) const {
    const std::size_t i =
        3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

// Size from the IHDR chunk (PNG signature, then IHDR: width, height as big-endian uint32).
inline std::pair<int, int> png_header_size(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::uint8_t h[24] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  static const std::uint8_t kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in || !std::equal(kSig, kSig + 8, h) || std::string(reinterpret_cast<char*>(h + 12), 4) != "IHDR")
    throw std::runtime_error(path.string() + ": not a PNG");
  auto be32 = [&](int o) { return static_cast<int>((h[o] << 24) | (h[o + 1] << 16) | (h[o + 2] << 8) | h[o + 3]); };
  return {be32(16), be32(20)};
}

// Decodes the whole image with libpng (throws on any decoding error: the file is not valid).
inline Image read_png(const std::filesystem::path& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) throw std::runtime_error(path.string() + ": " + png.message);
  png.format = PNG_FORMAT_RGB;
  Image img;
  img.width = static_cast<int>(png.width);
  img.height = static_cast<int>(png.height);
  img.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, img.rgb.data(), 0, nullptr))
    throw std::runtime_error(path.string() + ": " + png.message);
  return img;
}

inline double colour_distance(const Rgb& a, const Rgb& b) {
  const double dr = a[0] - b[0], dg = a[1] - b[1], db = a[2] - b[2];
  return std::sqrt(dr * dr + dg * dg + db * db);
}

// Distance of c to the polyline through the colour map's control points (RGB space): gnuplot
// interpolates linearly between them, so every colour-mapped pixel lies on it.
inline double distance_to_colour_map(const Rgb& c, const std::array<Rgb, 11>& map) {
  double best = 1e9;
  for (std::size_t i = 0; i + 1 < map.size(); ++i) {
    double ab[3], ac[3], t_num = 0.0, t_den = 0.0;
    for (int k = 0; k < 3; ++k) {
      ab[k] = map[i + 1][k] - map[i][k];
      ac[k] = c[k] - map[i][k];
      t_num += ab[k] * ac[k];
      t_den += ab[k] * ab[k];
    }
    const double t = t_den > 0.0 ? std::clamp(t_num / t_den, 0.0, 1.0) : 0.0;
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) d2 += (ac[k] - t * ab[k]) * (ac[k] - t * ab[k]);
    best = std::min(best, std::sqrt(d2));
  }
  return best;
}

inline double luminance(const Rgb& c) {
  return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
}

}  // namespace omni::test
