#include "doppler/peak_gradient.hpp"

#include <algorithm>
#include <cmath>

#include "doppler/doa.hpp"
#include "doppler/peaks.hpp"

namespace omni {
namespace {

struct Candidate {
  double shift_m;
  std::size_t track, peak;
};

TrackPoint point_of(const RangeLine& line, const Peak& peak) {
  return {line.stamp_s, line.mileage_m, line.p_world_radar, line.q_world_radar, peak};
}

}  // namespace

bool ratio_beyond_static(const Detection& d, const DopplerOptions& options, double window_travel_m) {
  const double excess = std::abs(d.ratio) - 1.0;
  // The odometry's random walk over the window's travel L: sigma sqrt(L), relative sigma / sqrt(L).
  // The fit's residuals see it only in part (the walk is smooth over one window).
  const double odometry_sigma =
      window_travel_m > 0.0 ? options.odometry_noise_per_sqrt_m / std::sqrt(window_travel_m) : 0.0;
  return excess > options.dynamic_ratio_margin &&
         excess > options.dynamic_sigma * std::hypot(d.ratio_sigma, odometry_sigma);
}

PeakGradientEstimator::PeakGradientEstimator(const DopplerOptions& options, const RadarParams& radar)
    : options_(options),
      radar_(radar),
      window_points_(window_points(options)),
      travel_(std::max({options.travel_direction_m, (window_points_ - 1) * options.accumulation_distance_m, 1e-6})) {}

void PeakGradientEstimator::extend(Track& track, const TrackPoint& point, std::vector<Detection>& out) {
  track.window.push_back(point);
  if (static_cast<int>(track.window.size()) > window_points_) track.window.pop_front();
  ++track.length;
  track.missed_lines = 0;
  track.last_mileage_m = point.mileage_m;
  if (static_cast<int>(track.window.size()) < window_points_) return;
  DoaSums doa;
  Detection d = fit_window(track.window, &doa);
  d.track_id = track.id;
  const double window_travel_m = track.window.back().mileage_m - track.window.front().mileage_m;
  // Longer than the window: over doppler.travel_direction_m in the radar's frame; else the
  // window's own chord (fit_window).
  if (options_.travel_direction_m > window_travel_m)
    if (auto v = travel_.direction(track.window.front().mileage_m, d.q_world_radar)) d.v_dir_world = *v;
  if (options_.odometry_noise_per_sqrt_m > 0.0 && window_travel_m > 0.0) {
    // What the fit's residuals do not see: the mileage's walk over the window scales v_D / v_R,
    // the positions' sideways walk over the direction's span turns the direction of travel.
    d.odometry_ratio_sigma = std::abs(d.ratio) * options_.odometry_noise_per_sqrt_m / std::sqrt(window_travel_m);
    d.direction_sigma_rad = options_.odometry_noise_per_sqrt_m / std::sqrt(std::max(travel_.span_m(), window_travel_m));
  }
  // A rough fit took peaks of two reflectors (a track that jumped between them): its slope is
  // evidence of neither motion nor rest, and it is not mapped.
  if (options_.max_fit_rms_m > 0.0 && d.fit_rms_m > options_.max_fit_rms_m) {
    ++stats_.rejected_fit;
    return;
  }
  // One window's standard error rests on a few degrees of freedom and is itself noisy; the
  // track's pooled value (RMS over its smooth fits so far) keeps a lucky small one from passing a fit
  // as certain (the dynamic test, the cross-range gate).
  track.ratio_var_sum += d.ratio_sigma * d.ratio_sigma;
  ++track.fits;
  d.ratio_sigma = std::max(d.ratio_sigma, std::sqrt(track.ratio_var_sum / static_cast<double>(track.fits)));
  if (std::abs(d.ratio) > 1.0) {
    if (ratio_beyond_static(d, options_, window_travel_m)) {
      ++stats_.rejected_ratio;
      if (++track.over_speed_fits >= options_.dynamic_min_fits && !track.dynamic) {
        track.dynamic = true;
        ++stats_.dynamic_tracks;
      }
      return;
    }
    // Within the fit's noise of the physical limit: a static reflector at alpha ~ 0.
    ++stats_.edge_ratio;
    d.ratio = std::copysign(1.0, d.ratio);
  }
  track.over_speed_fits = 0;
  if (track.dynamic) {
    ++stats_.suppressed_dynamic;
    return;
  }
  if (d.snr_db >= options_.doa_min_snr_db) {
    d.doa_theta_rad =
        doa_theta(doa.cross, doa.cross_abs, radar_.wavelength_m(), radar_.rx_spacing_m, options_.doa_min_coherence);
    d.doa_coherence = doa.cross_abs > 0.0 ? std::abs(doa.cross) / doa.cross_abs : 0.0;
    d.doa_elevation_rad = doa_theta(doa.cross_el, doa.cross_el_abs, radar_.wavelength_m(), radar_.rx_spacing_m,
                                    options_.doa_min_coherence);
  }
  if (d.doa_theta_rad) ++stats_.doa_known;
  out.push_back(d);
}

std::vector<Detection> PeakGradientEstimator::push(const RangeLine& line) {
  ++stats_.lines;
  std::vector<Detection> out;
  ended_tracks_.clear();
  if (last_mileage_m_ && line.mileage_m - *last_mileage_m_ < options_.min_line_travel_m) {
    // Standing still: no range change to read; the tracks wait for motion.
    ++stats_.skipped_still;
    last_peaks_.clear();
    last_line_moved_ = false;
    return out;
  }
  last_mileage_m_ = line.mileage_m;
  if (options_.travel_direction_m > 0.0) travel_.push(line.mileage_m, line.p_world_radar, line.q_world_radar);
  std::vector<Peak> peaks = find_peaks(line, options_);
  attach_doa(line, peaks);
  stats_.peaks += static_cast<long>(peaks.size());
  last_line_moved_ = true;

  std::vector<Candidate> candidates;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    const Track& track = tracks_[t];
    const double travel_m = line.mileage_m - track.last_mileage_m;
    for (std::size_t j = 0; j < peaks.size(); ++j) {
      if (within_search_area(track.window.back().peak, peaks[j], travel_m, options_))
        candidates.push_back({std::abs(peaks[j].range_m - track.window.back().peak.range_m), t, j});
    }
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.shift_m < b.shift_m; });
  std::vector<bool> track_used(tracks_.size(), false), peak_used(peaks.size(), false);
  for (const Candidate& c : candidates) {
    if (track_used[c.track] || peak_used[c.peak]) continue;
    track_used[c.track] = peak_used[c.peak] = true;
    ++stats_.matched;
    extend(tracks_[c.track], point_of(line, peaks[c.peak]), out);
  }
  for (std::size_t t = 0; t < tracks_.size(); ++t)
    if (!track_used[t]) ++tracks_[t].missed_lines;
  std::erase_if(tracks_, [&](const Track& tr) {
    const bool ended = tr.missed_lines > options_.max_track_gap_lines;
    if (ended) ended_tracks_.push_back(tr.id);
    return ended;
  });
  for (std::size_t j = 0; j < peaks.size(); ++j) {
    if (peak_used[j]) continue;
    Track track;
    track.id = next_track_id_++;
    ++stats_.tracks;
    extend(track, point_of(line, peaks[j]), out);
    tracks_.push_back(std::move(track));
  }
  std::sort(out.begin(), out.end(), [](const Detection& a, const Detection& b) { return a.range_m < b.range_m; });
  last_peaks_ = std::move(peaks);  // kept for free space (last_peaks())
  return out;
}

}  // namespace omni
