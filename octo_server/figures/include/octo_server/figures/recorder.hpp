#pragma once
// Records, while the pipeline runs, what the run figures need (octo_server/figures/data.hpp), in bounded
// memory: the binned (and range-compensated) range lines' magnitudes, every detection's v_D / v_R and the per-bin DOA
// over its FWHM, all on one mileage raster (octo_server/figures/raster.hpp), and the radar path.

#include <deque>
#include <string>
#include <vector>

#include "octo_server/config/app_config.hpp"
#include "octo_server/figures/data.hpp"
#include "octo_server/figures/raster.hpp"
#include "octo_server/map/radar_map.hpp"
#include "octo_server/pipeline/pipeline.hpp"

namespace omni {

class FigureRecorder : public PipelineObserver {
 public:
  static constexpr int kMaxRows = 1024;  // raster rows kept (rows merge beyond)
  static constexpr std::size_t kMaxPathPoints = 4096;
  static constexpr double kMaxDoaDeg = 60.0;  // DOA clipped to +-this

  // Uses the radar constants (wavelength, Rx spacing), radar.inverted, doppler.d_mute_m, the
  // range compensation (applied to the recorded magnitudes, as peak detection sees them) and the
  // accumulation distance (initial row height) of `config`.
  FigureRecorder(const AppConfig& config, std::string run_name, std::string source);

  void on_line(const RangeLine& line) override;
  void on_detection(const Detection& detection, const std::optional<Vec3>& p_world) override;

  // Everything recorded, plus the slice, the highest echo intensity of the occupied voxels over
  // each occupied slice cell (z band of `map`'s options) and the truth objects (nullptr: none).
  FigureData finish(const SliceGrid& slice, const RadarMap& map, const GroundTruth* truth) const;

  long lines() const { return lines_; }
  long detections() const { return detections_; }
  // Detections not drawn: their range line had left the look-up window, or range / FWHM were
  // not finite (0 in normal runs).
  long unplaced_detections() const { return unplaced_; }
  // Lines with a different number of range bins than the first one (not drawn).
  long skipped_lines() const { return skipped_lines_; }

 private:
  struct RecentLine {
    double stamp_s;
    double mileage_m;
    std::vector<float> doa_deg;  // per range bin
  };
  void add_path_point(const Vec2& p);

  std::string run_name_, source_;
  double wavelength_m_, rx_spacing_m_, doa_sign_, d_mute_m_, row_m_;
  RangeCompensation range_compensation_;
  std::size_t recent_capacity_;
  std::optional<MileageRaster> raster_;  // created at the first line (bin count, bin size)
  std::deque<RecentLine> recent_;
  std::vector<Vec2> path_;
  double path_step_m_ = 0.005;
  std::optional<Vec2> last_position_;
  long lines_ = 0, detections_ = 0, unplaced_ = 0, skipped_lines_ = 0;
};

// Highest intensity_at() over the occupied max-depth voxels above slice cell (ix, iy) with
// centre z in [map.options().slice_z_min_m, slice_z_max_m], for every kOccupied cell.
std::vector<OccupiedCell> occupied_intensities(const SliceGrid& slice, const RadarMap& map);

}  // namespace omni
