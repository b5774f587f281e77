// The map figure: slice (free / unknown as fixed greys, occupied cells by echo intensity), the
// radar path and the ground-truth outlines.
#include <algorithm>
#include <cmath>
#include <limits>
#include <locale>
#include <sstream>

#include "octo_server/figures/gnuplot.hpp"
#include "octo_server/figures/plots.hpp"

namespace omni {

namespace {

constexpr double kPadding_m = 0.15;
constexpr double kPointMarkerRadius_m = 0.02;
constexpr double kMinLongSidePx = 700.0, kMaxLongSidePx = 3000.0, kMinShortSidePx = 360.0;

struct Box {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
  double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
  void add(double x, double y, double r = 0.0) {
    x0 = std::min(x0, x - r);
    y0 = std::min(y0, y - r);
    x1 = std::max(x1, x + r);
    y1 = std::max(y1, y + r);
  }
  bool empty() const { return !(x0 <= x1 && y0 <= y1); }
};

std::ostringstream script_stream() {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(12);
  return s;
}

// `set object` / `set arrow` lines outlining the truth objects.
std::string truth_outlines(const std::vector<TruthObject>& objects) {
  std::ostringstream s = script_stream();
  const std::string colour = "lc rgb '" + hex(kMapTruth) + "' lw 1.5";
  int object_id = 10, arrow_id = 10;
  for (const TruthObject& o : objects) {
    if (o.kind == ObjectKind::Wall) {
      s << "set arrow " << arrow_id++ << " from " << o.a_xy.x() << "," << o.a_xy.y() << " to " << o.b_xy.x() << ","
        << o.b_xy.y() << " nohead front " << colour << "\n";
    } else {
      const double r = o.kind == ObjectKind::Point ? kPointMarkerRadius_m : o.radius_m;
      s << "set object " << object_id++ << " circle at " << o.center_xy.x() << "," << o.center_xy.y() << " size " << r
        << " front fillstyle empty border " << colour << "\n";
    }
  }
  return s.str();
}

}  // namespace

FigureLayout map_layout(const FigureData& d, bool overlay) {
  Box box;
  auto add_grid = [&](const SliceGrid& g) {
    if (g.empty()) return;
    box.add(g.origin_x_m, g.origin_y_m);
    box.add(g.origin_x_m + g.width * g.resolution_m, g.origin_y_m + g.height * g.resolution_m);
  };
  add_grid(d.slice);
  if (overlay && d.lidar) add_grid(*d.lidar);
  for (const Vec2& p : d.path_xy) box.add(p.x(), p.y());
  if (d.truth) {
    for (const TruthObject& o : *d.truth) {
      if (o.kind == ObjectKind::Wall) {
        box.add(o.a_xy.x(), o.a_xy.y());
        box.add(o.b_xy.x(), o.b_xy.y());
      } else {
        box.add(o.center_xy.x(), o.center_xy.y(), std::max(o.radius_m, kPointMarkerRadius_m));
      }
    }
  }
  if (box.empty()) box = {-1.0, -1.0, 1.0, 1.0};
  FigureLayout l;
  l.margin_top_px = 100;  // title, then the key
  l.x_min = box.x0 - kPadding_m;
  l.x_max = box.x1 + kPadding_m;
  l.y_min = box.y0 - kPadding_m;
  l.y_max = box.y1 + kPadding_m;
  // Up to one pixel per slice cell along the longer side, within [kMinLongSidePx, kMaxLongSidePx].
  const double dx = l.x_max - l.x_min, dy = l.y_max - l.y_min, long_m = std::max(dx, dy);
  const double cell_m = d.slice.resolution_m > 0.0 ? d.slice.resolution_m : 0.025;
  const double long_px = std::clamp(long_m / cell_m, kMinLongSidePx, kMaxLongSidePx);
  const double px_per_m = long_px / long_m;
  const double plot_w = std::max(dx * px_per_m, kMinShortSidePx), plot_h = std::max(dy * px_per_m, kMinShortSidePx);
  l.width_px = static_cast<int>(std::ceil(plot_w)) + l.margin_left_px + l.margin_right_px;
  l.height_px = static_cast<int>(std::ceil(plot_h)) + l.margin_bottom_px + l.margin_top_px;
  l.equalize_aspect();
  return l;
}

namespace detail {

std::string map_script(const FigureData& d, const PlotWorkspace& ws, const std::string& out_path, bool overlay) {
  overlay = overlay && d.lidar.has_value();
  const FigureLayout layout = map_layout(d, overlay);
  std::ostringstream s = script_stream();
  const std::string what = overlay ? ": radar slice over the lidar map" : ": reprojection map (2D slice)";
  s << gnuplot_frame(layout, out_path, d.run_name + what + "  (" + d.source + ")", "x (m, map frame)",
                     "y (m, map frame)", "echo magnitude of occupied cells (dBV)")
    << gnuplot_palette(kViridis)
    << gnuplot_background(kMapUnknown)
    // The key sits in the top margin, left above the plot, so it hides no map cell.
    << "set key at screen " << layout.left() << ", screen " << layout.top() + 4.0 / layout.height_px
    << " left bottom horizontal Left reverse nobox samplen 2 width 2\n"
    << "set title offset 0, 1.5\n";

  // Colour range of the occupied cells.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const OccupiedCell& c : d.occupied) {
    if (!(c.intensity_v > 0.0f)) continue;
    const double db = 20.0 * std::log10(static_cast<double>(c.intensity_v));
    lo = std::min(lo, db);
    hi = std::max(hi, db);
  }
  if (!(lo <= hi)) {
    lo = -60.0;
    hi = 0.0;
  }
  if (hi - lo < 1.0) lo = hi - 1.0;
  s << "set cbrange [" << lo << ":" << hi << "]\n";
  if (d.truth) s << truth_outlines(*d.truth);

  std::string plots;
  auto grid_geometry = [](const SliceGrid& grid) {
    std::ostringstream geometry = script_stream();
    geometry << " binary array=(" << grid.width << "," << grid.height << ") dx=" << grid.resolution_m
             << " dy=" << grid.resolution_m << " origin=(" << grid.origin_x_m + 0.5 * grid.resolution_m << ","
             << grid.origin_y_m + 0.5 * grid.resolution_m << ")";
    return geometry.str();
  };
  if (overlay && !d.lidar->empty()) {
    // The lidar map as the background: occupied black, free and unknown as in the map figure.
    const SliceGrid& l = *d.lidar;
    std::vector<std::uint8_t> rgb(3 * l.cells.size());
    for (std::size_t i = 0; i < l.cells.size(); ++i) {
      const Rgb& c = l.cells[i] == SliceGrid::kOccupied ? kLidarOccupied
                     : l.cells[i] == SliceGrid::kFree   ? kMapFree
                                                        : kMapUnknown;
      std::copy(c.begin(), c.end(), rgb.begin() + static_cast<std::ptrdiff_t>(3 * i));
    }
    plots += gnuplot_quote(ws.write("lidar.bin", rgb.data(), rgb.size()).string()) + grid_geometry(l) +
             " format='%uchar%uchar%uchar' with rgbimage notitle, ";
    plots += "NaN with boxes fc rgb '" + hex(kLidarOccupied) + "' fs solid title 'lidar occupied', ";
  }
  const SliceGrid& g = d.slice;
  if (!g.empty()) {
    std::vector<std::uint8_t> rgb(3 * g.cells.size());
    std::vector<float> occupied_db(g.cells.size(), std::numeric_limits<float>::quiet_NaN());
    for (std::size_t i = 0; i < g.cells.size(); ++i) {
      const Rgb& c = g.cells[i] == SliceGrid::kUnknown ? kMapUnknown : kMapFree;
      std::copy(c.begin(), c.end(), rgb.begin() + static_cast<std::ptrdiff_t>(3 * i));
    }
    for (const OccupiedCell& c : d.occupied) {
      const std::size_t i =
          static_cast<std::size_t>(c.iy) * static_cast<std::size_t>(g.width) + static_cast<std::size_t>(c.ix);
      occupied_db[i] = c.intensity_v > 0.0f ? static_cast<float>(20.0 * std::log10(static_cast<double>(c.intensity_v)))
                                            : static_cast<float>(lo);
    }
    const std::string geometry = grid_geometry(g);
    if (!overlay)
      plots += gnuplot_quote(ws.write("slice.bin", rgb.data(), rgb.size()).string()) + geometry +
               " format='%uchar%uchar%uchar' with rgbimage notitle, ";
    plots += gnuplot_quote(ws.write_floats("occupied.bin", occupied_db).string()) + geometry +
             " format='%float32' with image notitle, ";
  } else {
    // Keeps the colour box when nothing was mapped.
    const float nan = std::numeric_limits<float>::quiet_NaN();
    plots += gnuplot_quote(ws.write("occupied.bin", &nan, sizeof nan).string()) +
             " binary array=(1,1) format='%float32' with image notitle, ";
  }
  if (!d.path_xy.empty()) {
    std::ostringstream path = script_stream();
    for (const Vec2& p : d.path_xy) path << p.x() << " " << p.y() << "\n";
    const std::string text = path.str();
    plots += gnuplot_quote(ws.write("path.txt", text.data(), text.size()).string()) + " using 1:2 with lines lc rgb '" +
             hex(kMapPath) + "' lw 2 title 'radar path', ";
  }
  if (d.truth) plots += "NaN with lines lc rgb '" + hex(kMapTruth) + "' lw 1.5 title 'ground truth', ";
  plots.resize(plots.size() - 2);  // the last ", "
  s << "plot " << plots << "\n";
  return s.str();
}

}  // namespace detail
}  // namespace omni
