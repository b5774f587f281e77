#pragma once
// Look of the run figures: fixed pixel layouts (so the pixel <-> data mapping is exact and
// testable), colour maps and fixed colours, and the gnuplot lines that set them.

#include <array>
#include <cstdint>
#include <string>

namespace omni {

using Rgb = std::array<std::uint8_t, 3>;

// Viridis (perceptually uniform, monotonic lightness), sampled at 0, 0.1, ..., 1.
inline constexpr std::array<Rgb, 11> kViridis = {{{68, 1, 84},
                                                  {72, 36, 117},
                                                  {65, 68, 135},
                                                  {53, 95, 141},
                                                  {42, 120, 142},
                                                  {33, 145, 140},
                                                  {34, 168, 132},
                                                  {68, 191, 112},
                                                  {122, 209, 81},
                                                  {189, 223, 38},
                                                  {253, 231, 37}}};
// ColorBrewer PiYG (diverging pink / white / green, as in the thesis), low to high.
inline constexpr std::array<Rgb, 11> kPiYG = {{{142, 1, 82},
                                               {197, 27, 125},
                                               {222, 119, 174},
                                               {241, 182, 218},
                                               {253, 224, 239},
                                               {247, 247, 247},
                                               {230, 245, 208},
                                               {184, 225, 134},
                                               {127, 188, 65},
                                               {77, 146, 33},
                                               {39, 100, 25}}};

inline constexpr Rgb kEnergyNoData = {127, 127, 127};      // muted ranges, rows without lines
inline constexpr Rgb kDetectionBackground = {38, 38, 38};  // dark: cells without a detection
inline constexpr Rgb kMapUnknown = {90, 90, 90};
inline constexpr Rgb kMapFree = {207, 207, 207};
inline constexpr Rgb kLidarOccupied = {0, 0, 0};  // overlay: lidar occupied cells
inline constexpr Rgb kMapPath = {255, 0, 0};      // the radar's path
inline constexpr Rgb kMapTruth = {255, 0, 255};   // ground-truth outlines

// A figure of width_px x height_px whose plot area lies inside the given pixel margins and shows
// [x_min, x_max] x [y_min, y_max]; the colour bar sits in the right margin.
struct FigureLayout {
  int width_px = 960;
  int height_px = 720;
  int margin_left_px = 96, margin_right_px = 163, margin_bottom_px = 72, margin_top_px = 72;
  double x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;

  // The plot area's edges as screen fractions (0 = left / bottom edge of the image).
  double left() const { return static_cast<double>(margin_left_px) / width_px; }
  double right() const { return 1.0 - static_cast<double>(margin_right_px) / width_px; }
  double bottom() const { return static_cast<double>(margin_bottom_px) / height_px; }
  double top() const { return 1.0 - static_cast<double>(margin_top_px) / height_px; }

  // Image column of data x (0 = left edge of the image, fractional).
  double px_of_x(double x) const;
  // Image row of data y (0 = top edge of the image, fractional).
  double py_of_y(double y) const;
  double x_of_px(double px) const;
  double y_of_py(double py) const;
  double plot_width_px() const { return width_px - margin_left_px - margin_right_px; }
  double plot_height_px() const { return height_px - margin_bottom_px - margin_top_px; }

  // Widens the shorter data range about its centre so one metre spans as many pixels on x as on
  // y (the ranges must be non-empty).
  void equalize_aspect();
};

// "#rrggbb".
std::string hex(const Rgb& c);

// `set palette defined (...)` spreading `colours` evenly over the colour range.
std::string gnuplot_palette(const std::array<Rgb, 11>& colours);

// Terminal (pngcairo, size, no enhanced text), output file, margins, ranges, colour box beside
// the plot area, title and axis labels. Every string is quoted for gnuplot.
std::string gnuplot_frame(const FigureLayout& layout, const std::string& output_path, const std::string& title,
                          const std::string& x_label, const std::string& y_label, const std::string& cb_label);

// Fills the plot area with `colour` behind everything (what NaN pixels of an image show).
std::string gnuplot_background(const Rgb& colour);

}  // namespace omni
