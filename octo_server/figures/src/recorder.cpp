#include "octo_server/figures/recorder.hpp"

#include <algorithm>
#include <cmath>

#include "doppler/tracks.hpp"

namespace omni {

namespace {
enum Layer : int { kEnergy = 0, kRatio = 1, kDoa = 2 };
constexpr double kRadToDeg = 180.0 / M_PI;
}  // namespace

FigureRecorder::FigureRecorder(const AppConfig& config, std::string run_name, std::string source)
    : run_name_(std::move(run_name)),
      source_(std::move(source)),
      wavelength_m_(config.radar.wavelength_m()),
      rx_spacing_m_(config.radar.rx_spacing_m),
      doa_sign_(config.mount.inverted ? -1.0 : 1.0),
      d_mute_m_(config.doppler.d_mute_m),
      row_m_(config.doppler.accumulation_distance_m),
      range_compensation_(config.doppler.range_compensation),
      // A detection is reported for the centre line of its track window; the newest line lies at
      // most half a window (with gaps) ahead of it, and track fusion holds a detection back for at
      // most track_fusion_max_wait more detections of its track (with gaps) after that.
      recent_capacity_(
          static_cast<std::size_t>(window_points(config.doppler) +
                                   (config.geometry.track_fusion ? config.geometry.track_fusion_max_wait + 1 : 0)) *
              static_cast<std::size_t>(config.doppler.max_track_gap_lines + 1) +
          2) {}

void FigureRecorder::on_line(const RangeLine& line) {
  ++lines_;
  const int n_bins = static_cast<int>(line.magnitude.size());
  if (!raster_ && n_bins > 0 && line.bin_m > 0.0) raster_.emplace(3, n_bins, row_m_, line.bin_m, kMaxRows);
  if (!raster_ || n_bins != raster_->n_bins() || line.cross.size() != line.magnitude.size()) {
    ++skipped_lines_;
    return;
  }
  const int row = raster_->row_of(line.mileage_m);
  RecentLine recent{line.stamp_s, line.mileage_m, std::vector<float>(line.magnitude.size())};
  const double phase_to_sin = wavelength_m_ / (2.0 * M_PI * rx_spacing_m_);
  for (int k = 0; k < n_bins; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    const double range_m = k * line.bin_m;
    if (range_m >= d_mute_m_) {
      // What peak detection sees: the magnitude times f_r(range) when compensation is enabled.
      const double f_r = range_compensation_.enabled ? range_compensation_.factor(range_m) : 1.0;
      raster_->add(kEnergy, row, k, static_cast<float>(line.magnitude[i] * f_r));
    }
    const double s = std::clamp(phase_to_sin * std::arg(line.cross[i]), -1.0, 1.0);
    const double theta_deg = doa_sign_ * std::asin(s) * kRadToDeg;
    recent.doa_deg[i] = static_cast<float>(std::clamp(theta_deg, -kMaxDoaDeg, kMaxDoaDeg));
  }
  recent_.push_back(std::move(recent));
  if (recent_.size() > recent_capacity_) recent_.pop_front();
  add_path_point(line.p_world_radar.head<2>());
}

void FigureRecorder::on_detection(const Detection& d, const std::optional<Vec3>&) {
  ++detections_;
  auto it = std::find_if(recent_.rbegin(), recent_.rend(), [&](const RecentLine& l) { return l.stamp_s == d.stamp_s; });
  if (!raster_ || it == recent_.rend() || !std::isfinite(d.range_m) || !std::isfinite(d.fwhm_m)) {
    ++unplaced_;
    return;
  }
  const int row = raster_->row_of(it->mileage_m);
  const double bin_m = raster_->grid().bin_m;
  const double half = 0.5 * std::max(d.fwhm_m, 0.0);
  int k0 = static_cast<int>(std::ceil((d.range_m - half) / bin_m));
  int k1 = static_cast<int>(std::floor((d.range_m + half) / bin_m));
  if (k1 < k0) k0 = k1 = static_cast<int>(std::lround(d.range_m / bin_m));  // narrower than a bin
  k0 = std::max(k0, 0);
  k1 = std::min(k1, raster_->n_bins() - 1);
  for (int k = k0; k <= k1; ++k) {
    raster_->add(kRatio, row, k, static_cast<float>(d.ratio));
    raster_->add(kDoa, row, k, it->doa_deg[static_cast<std::size_t>(k)]);
  }
}

void FigureRecorder::add_path_point(const Vec2& p) {
  last_position_ = p;
  if (!path_.empty() && (p - path_.back()).norm() < path_step_m_) return;
  path_.push_back(p);
  if (path_.size() <= kMaxPathPoints) return;
  // Thin out: keep every other point (the first stays), and keep coarser spacing from now on.
  std::size_t w = 0;
  for (std::size_t r = 0; r < path_.size(); r += 2) path_[w++] = path_[r];
  path_.resize(w);
  path_step_m_ *= 2.0;
}

FigureData FigureRecorder::finish(const SliceGrid& slice, const RadarMap& map, const GroundTruth* truth) const {
  FigureData d;
  d.run_name = run_name_;
  d.source = source_;
  d.d_mute_m = d_mute_m_;
  if (raster_) {
    d.grid = raster_->grid();
    d.energy_v = raster_->means(kEnergy);
    d.range_compensated = range_compensation_.enabled;
    d.ratio = raster_->means(kRatio);
    d.doa_deg = raster_->means(kDoa);
  }
  d.path_xy = path_;
  if (last_position_ && (path_.empty() || path_.back() != *last_position_)) d.path_xy.push_back(*last_position_);
  d.slice = slice;
  d.occupied = occupied_intensities(slice, map);
  if (truth) d.truth = truth->objects;
  return d;
}

std::vector<OccupiedCell> occupied_intensities(const SliceGrid& slice, const RadarMap& map) {
  std::vector<OccupiedCell> out;
  const octomap::OcTree& tree = map.tree();
  const double z_min = map.options().slice_z_min_m, z_max = map.options().slice_z_max_m;
  const double res = tree.getResolution();
  for (int iy = 0; iy < slice.height; ++iy) {
    for (int ix = 0; ix < slice.width; ++ix) {
      if (slice.at(ix, iy) != SliceGrid::kOccupied) continue;
      const Vec2 c = slice.center(ix, iy);
      double best = 0.0;
      for (double z = std::floor(z_min / res) * res + 0.5 * res - res; z <= z_max + 1e-9; z += res) {
        octomap::OcTreeKey key;
        if (!tree.coordToKeyChecked(c.x(), c.y(), z, key)) continue;
        const double zc = tree.keyToCoord(key[2]);
        if (zc < z_min || zc > z_max) continue;
        const octomap::OcTreeNode* node = tree.search(key);
        if (node && tree.isNodeOccupied(node)) best = std::max(best, map.intensity_at(key));
      }
      out.push_back({ix, iy, static_cast<float>(best)});
    }
  }
  return out;
}

}  // namespace omni
