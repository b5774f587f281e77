#pragma once
// What the run figures (octo_server/figures/plots.hpp) are drawn from, in compact form: rasters of range bin
// over radar mileage, the radar path, the slice with the echo intensity of its occupied cells and
// the ground truth. Saved next to the maps as PREFIX_figdata.cbor so `radar_plot PREFIX` can
// redraw the figures of a finished run.

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "octo_server/map/slice.hpp"
#include "radar_io/core/ground_truth.hpp"

namespace omni {

// Rows over radar mileage x columns over down range; row r covers mileage
// [r, r + 1) * row_m, column k holds range bin k (range k * bin_m). NaN marks "no data".
struct MileageGrid {
  int n_rows = 0;
  int n_bins = 0;
  double row_m = 0.0;
  double bin_m = 0.0;

  std::size_t cells() const { return static_cast<std::size_t>(n_rows) * static_cast<std::size_t>(n_bins); }
  double max_range_m() const { return n_bins * bin_m; }
  double max_mileage_m() const { return n_rows * row_m; }
};

// An occupied slice cell and the highest mean echo magnitude of the occupied voxels above it.
struct OccupiedCell {
  int ix = 0;
  int iy = 0;
  float intensity_v = 0.0f;
};

struct FigureData {
  std::string run_name;   // titles: usually the output prefix's file name
  std::string source;     // Source::describe()
  double d_mute_m = 0.0;  // ranges below were muted by the pipeline (not drawn)

  MileageGrid grid;
  std::vector<float> energy_v;     // grid.cells(): mean magnitude of the lines of each row (volts)
  bool range_compensated = false;  // energy_v includes the pipeline's f_r(range)
  std::vector<float> ratio;        // grid.cells(): mean v_D / v_R of the detections covering a cell
  std::vector<float> doa_deg;      // grid.cells(): mean DOA over the detections, clipped to +-60 deg

  std::vector<Vec2> path_xy;  // radar positions (world xy, as mapped), in travel order

  SliceGrid slice;
  std::vector<OccupiedCell> occupied;  // every kOccupied cell of the slice

  std::optional<std::vector<TruthObject>> truth;  // when the source knows it
  std::optional<SliceGrid> lidar;                 // the lidar map (world frame) when the source has one (a bag's /map)
};

// A figure data file that cannot be read back; what() names the file and the key.
class FigureDataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// File name of the figure data of an output prefix: PREFIX_figdata.cbor.
std::filesystem::path figure_data_path(const std::string& prefix);

// Checks the sizes of every array against the grid and the slice; throws FigureDataError
// (prefixed with `what_for`) naming the first inconsistent field.
void validate_figure_data(const FigureData& data, const std::string& what_for);

// CBOR (RFC 8949) map with the arrays as little-endian binary strings; written atomically.
// Throws ExportError when the file cannot be written.
void save_figure_data(const FigureData& data, const std::filesystem::path& path);

// Reads and validates a file written by save_figure_data. Throws FigureDataError naming the file
// and the offending key.
FigureData load_figure_data(const std::filesystem::path& path);

}  // namespace omni
