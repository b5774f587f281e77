#pragma once
// The run figures of thesis section 5.2, drawn by gnuplot (octo_server/figures/gnuplot.hpp) from FigureData:
//   PREFIX_energy.png   binned range profiles over radar mileage, dBV, viridis
//   PREFIX_doppler.png  each detection's v_D / v_R over its FWHM, PiYG centred on 0
//   PREFIX_doa.png      the DOA over the same cells, PiYG, clipped at +-60 deg
//   PREFIX_map.png      top view of the slice, occupied cells by echo intensity (dBV, viridis),
//                       the radar path in red and the ground truth outlined in magenta
//   PREFIX_overlay.png  the same radar cells over the lidar map (black: lidar occupied), when
//                       the source has one (thesis figure 5.2e)
// Each is written atomically and has axes with units, a title naming the run and a colour bar.

#include <filesystem>
#include <string>
#include <vector>

#include "octo_server/figures/data.hpp"
#include "octo_server/figures/style.hpp"

namespace omni {

enum class FigureKind { Energy, Doppler, Doa, Map, Overlay };

inline constexpr FigureKind kAllFigures[] = {FigureKind::Energy, FigureKind::Doppler, FigureKind::Doa, FigureKind::Map};

// The figures a run's data gives: kAllFigures, plus Overlay when data.lidar is set.
std::vector<FigureKind> figures_of(const FigureData& data);

// "energy", "doppler", "doa", "map", "overlay".
const char* figure_name(FigureKind kind);

// PREFIX_<name>.png.
std::filesystem::path figure_path(const std::string& prefix, FigureKind kind);

// Layout of the energy, Doppler and DOA figures: down range [0, grid.max_range_m()] on x, radar
// mileage [0, grid.max_mileage_m()] on y (1 x 1 m when the grid is empty), 960 x 720 px.
FigureLayout raster_layout(const FigureData& data);

// Layout of the map figure: the slice, the path and the truth with 0.15 m around them, equal
// metres per pixel on both axes. The plot area gets up to one pixel per slice cell: its longer
// side 700 to 3000 px, its shorter side at least 360 px (plus the margins of FigureLayout).
FigureLayout map_layout(const FigureData& data, bool overlay = false);

// Colour range of the energy figure (dBV): from max(1st percentile, max - 60 dB) to the maximum
// of the recorded cells; [-60, 0] when there is none.
std::pair<double, double> energy_colour_range_db(const FigureData& data);

// Draws one figure to `path` (atomically). Throws GnuplotError or ExportError.
void draw_figure(FigureKind kind, const FigureData& data, const std::filesystem::path& path,
                 const std::filesystem::path& gnuplot);

// Draws every figure under `prefix`; returns the paths written.
std::vector<std::filesystem::path> draw_all_figures(const FigureData& data, const std::string& prefix,
                                                    const std::filesystem::path& gnuplot);

// What `octo_server --figures` writes: PREFIX_figdata.cbor (for radar_plot), then every figure.
// Returns the paths written. Throws ExportError or GnuplotError.
std::vector<std::filesystem::path> save_run_figures(const FigureData& data, const std::string& prefix,
                                                    const std::filesystem::path& gnuplot);

class PlotWorkspace;
namespace detail {
// gnuplot script of the map figure writing to out_path; its data files go into `workspace`.
// overlay: the lidar map (data.lidar) replaces the radar slice's free / unknown background.
std::string map_script(const FigureData& data, const PlotWorkspace& workspace, const std::string& out_path,
                       bool overlay = false);
}  // namespace detail

}  // namespace omni
