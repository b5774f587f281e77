#include "octo_server/figures/plots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <locale>
#include <sstream>

#include "octo_server/export/atomic_file.hpp"
#include "octo_server/figures/gnuplot.hpp"

namespace omni {
namespace fs = std::filesystem;

namespace {

std::string title_of(const FigureData& d, const std::string& what) {
  return d.run_name + ": " + what + "  (" + d.source + ")";
}

// `with image` plot of a row-major n_bins x n_rows float raster; an empty grid plots one NaN
// cell so the colour box is still drawn.
std::string raster_plot(const FigureData& d, const std::vector<float>& values, const PlotWorkspace& ws,
                        const std::string& name) {
  MileageGrid g = d.grid;
  std::vector<float> v = values;
  if (g.cells() == 0) {
    g = {1, 1, 1.0, 1.0};
    v = {std::numeric_limits<float>::quiet_NaN()};
  }
  const fs::path file = ws.write_floats(name, v);
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(12);
  s << "plot " << gnuplot_quote(file.string()) << " binary array=(" << g.n_bins << "," << g.n_rows
    << ") format='%float32' dx=" << g.bin_m << " dy=" << g.row_m << " origin=(0," << 0.5 * g.row_m
    << ") with image notitle\n";
  return s.str();
}

std::string number(double v) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(12);
  s << v;
  return s.str();
}

const char* kRangeLabel = "down range (m)";
const char* kMileageLabel = "cross range: radar mileage (m)";

std::string energy_script(const FigureData& d, const PlotWorkspace& ws, const std::string& out) {
  std::vector<float> db(d.energy_v.size(), std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < db.size(); ++i)
    if (d.energy_v[i] > 0.0f) db[i] = 20.0f * std::log10(d.energy_v[i]);
  const auto [lo, hi] = energy_colour_range_db(d);
  std::string s =
      gnuplot_frame(raster_layout(d), out, title_of(d, "input energy"), kRangeLabel, kMileageLabel,
                    d.range_compensated ? "echo magnitude x f_r (dB, range-compensated)" : "echo magnitude (dBV)");
  s += gnuplot_palette(kViridis) + gnuplot_background(kEnergyNoData);
  s += "set cbrange [" + number(lo) + ":" + number(hi) + "]\n";
  if (d.d_mute_m > 0.0 && d.d_mute_m < raster_layout(d).x_max) {
    s += "set arrow 1 from " + number(d.d_mute_m) + ", graph 0 to " + number(d.d_mute_m) +
         ", graph 1 nohead front lc rgb '#ffffff' dt 2 lw 1\n";
    s += "set label 1 'd_mute' at " + number(d.d_mute_m) +
         ", graph 0.975 left offset 0.5,0 front textcolor rgb '#ffffff'\n";
  }
  return s + raster_plot(d, db, ws, "energy.bin");
}

std::string detection_script(const FigureData& d, const PlotWorkspace& ws, const std::string& out, bool doa) {
  std::string s =
      doa ? gnuplot_frame(raster_layout(d), out, title_of(d, "direction of arrival over the detected peaks"),
                          kRangeLabel, kMileageLabel, "DOA (deg, positive towards the sensor's +y)")
          : gnuplot_frame(raster_layout(d), out, title_of(d, "Doppler estimation (peak gradient)"), kRangeLabel,
                          kMileageLabel, "v_D / v_R (positive: closing)");
  s += gnuplot_palette(kPiYG) + gnuplot_background(kDetectionBackground);
  s += doa ? "set cbrange [-60:60]\nset cbtics 20\n" : "set cbrange [-1:1]\nset cbtics 0.25\n";
  return s + raster_plot(d, doa ? d.doa_deg : d.ratio, ws, doa ? "doa.bin" : "ratio.bin");
}

}  // namespace

const char* figure_name(FigureKind kind) {
  switch (kind) {
    case FigureKind::Energy:
      return "energy";
    case FigureKind::Doppler:
      return "doppler";
    case FigureKind::Doa:
      return "doa";
    case FigureKind::Map:
      return "map";
    case FigureKind::Overlay:
      return "overlay";
  }
  return "figure";
}

fs::path figure_path(const std::string& prefix, FigureKind kind) {
  return fs::path(prefix + "_" + figure_name(kind) + ".png");
}

FigureLayout raster_layout(const FigureData& d) {
  FigureLayout l;
  l.width_px = 960;
  l.height_px = 720;
  if (d.grid.cells() > 0) {
    l.x_max = d.grid.max_range_m();
    l.y_max = d.grid.max_mileage_m();
  }
  return l;
}

std::pair<double, double> energy_colour_range_db(const FigureData& d) {
  std::vector<float> db;
  for (float v : d.energy_v)
    if (v > 0.0f && std::isfinite(v)) db.push_back(20.0f * std::log10(v));
  if (db.empty()) return {-60.0, 0.0};
  const double hi = *std::max_element(db.begin(), db.end());
  auto p01 = db.begin() + static_cast<std::ptrdiff_t>(db.size() / 100);
  std::nth_element(db.begin(), p01, db.end());
  const double lo = std::max(static_cast<double>(*p01), hi - 60.0);
  return {lo < hi ? lo : hi - 1.0, hi};
}

void draw_figure(FigureKind kind, const FigureData& data, const fs::path& path, const fs::path& gnuplot) {
  write_file_atomically(path, [&](const fs::path& tmp) {
    const PlotWorkspace ws;
    std::string script;
    switch (kind) {
      case FigureKind::Energy:
        script = energy_script(data, ws, tmp.string());
        break;
      case FigureKind::Doppler:
        script = detection_script(data, ws, tmp.string(), false);
        break;
      case FigureKind::Doa:
        script = detection_script(data, ws, tmp.string(), true);
        break;
      case FigureKind::Map:
        script = detail::map_script(data, ws, tmp.string());
        break;
      case FigureKind::Overlay:
        if (!data.lidar) throw std::invalid_argument("the overlay figure needs a lidar map");
        script = detail::map_script(data, ws, tmp.string(), true);
        break;
    }
    run_gnuplot(gnuplot, ws, script);
  });
}

std::vector<FigureKind> figures_of(const FigureData& data) {
  std::vector<FigureKind> kinds(std::begin(kAllFigures), std::end(kAllFigures));
  if (data.lidar) kinds.push_back(FigureKind::Overlay);
  return kinds;
}

std::vector<fs::path> draw_all_figures(const FigureData& data, const std::string& prefix, const fs::path& gnuplot) {
  std::vector<fs::path> written;
  for (FigureKind kind : figures_of(data)) {
    written.push_back(figure_path(prefix, kind));
    draw_figure(kind, data, written.back(), gnuplot);
  }
  return written;
}

std::vector<fs::path> save_run_figures(const FigureData& data, const std::string& prefix, const fs::path& gnuplot) {
  const fs::path data_path = figure_data_path(prefix);
  save_figure_data(data, data_path);
  std::vector<fs::path> written = draw_all_figures(data, prefix, gnuplot);
  written.insert(written.begin(), data_path);
  return written;
}

}  // namespace omni
