#include "doppler/peak_gradient.hpp"

#include <algorithm>
#include <cmath>

#include "doppler/peaks.hpp"

namespace omni {
namespace {

struct Candidate {
  double distance_m;
  std::size_t prev, cur;
};

Detection make_detection(const RangeLine& a, const Peak& pa, const RangeLine& b, const Peak& pb,
                         double travel_m) {
  Detection d;
  d.stamp_s = 0.5 * (a.stamp_s + b.stamp_s);
  d.range_m = 0.5 * (pa.range_m + pb.range_m);
  d.ratio = -(pb.range_m - pa.range_m) / travel_m;
  d.height = 0.5 * (pa.height + pb.height);
  d.fwhm_m = 0.5 * (pa.fwhm_m + pb.fwhm_m);
  d.snr_db = 0.5 * (pa.snr_db + pb.snr_db);
  d.p_world_radar = 0.5 * (a.p_world_radar + b.p_world_radar);
  d.q_world_radar = a.q_world_radar.slerp(0.5, b.q_world_radar);
  const Vec3 step = b.p_world_radar - a.p_world_radar;
  const double step_norm = step.norm();
  d.v_dir_world = step_norm > 0.0 ? Vec3(step / step_norm) : Vec3(a.q_world_radar * Vec3::UnitX());
  return d;
}

}  // namespace

std::vector<Detection> match_peaks(const RangeLine& previous, const std::vector<Peak>& previous_peaks,
                                   const RangeLine& current, const std::vector<Peak>& current_peaks,
                                   const DopplerOptions& options, PeakGradientStats& stats) {
  const double travel_m = current.mileage_m - previous.mileage_m;
  std::vector<Detection> detections;
  if (!(travel_m > 0.0)) return detections;
  const double max_shift_m = options.loc_search_area * travel_m;
  const double max_log_change = options.value_search_area_per_m * travel_m;

  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < previous_peaks.size(); ++i) {
    for (std::size_t j = 0; j < current_peaks.size(); ++j) {
      const double shift = std::abs(current_peaks[j].range_m - previous_peaks[i].range_m);
      if (shift > max_shift_m) continue;
      const double log_change = std::abs(std::log(current_peaks[j].height / previous_peaks[i].height));
      if (log_change > max_log_change) continue;
      candidates.push_back({shift, i, j});
    }
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.distance_m < b.distance_m; });
  std::vector<bool> used_prev(previous_peaks.size(), false), used_cur(current_peaks.size(), false);
  for (const Candidate& c : candidates) {
    if (used_prev[c.prev] || used_cur[c.cur]) continue;
    used_prev[c.prev] = used_cur[c.cur] = true;
    ++stats.matched;
    Detection d = make_detection(previous, previous_peaks[c.prev], current, current_peaks[c.cur], travel_m);
    if (std::abs(d.ratio) > 1.0) {
      ++stats.rejected_ratio;
      continue;
    }
    detections.push_back(d);
  }
  std::sort(detections.begin(), detections.end(),
            [](const Detection& a, const Detection& b) { return a.range_m < b.range_m; });
  return detections;
}

std::vector<Detection> PeakGradientEstimator::push(RangeLine line) {
  ++stats_.lines;
  std::vector<Peak> peaks = find_peaks(line, options_);
  stats_.peaks += static_cast<long>(peaks.size());
  std::vector<Detection> detections;
  if (previous_) {
    if (line.mileage_m - previous_->mileage_m < options_.min_line_travel_m) {
      // Standing still: no range change to read; keep the older line as the reference.
      ++stats_.skipped_still;
      return detections;
    }
    detections = match_peaks(*previous_, previous_peaks_, line, peaks, options_, stats_);
  }
  previous_ = std::move(line);
  previous_peaks_ = std::move(peaks);
  return detections;
}

}  // namespace omni
