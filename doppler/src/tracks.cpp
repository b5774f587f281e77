#include "doppler/tracks.hpp"

#include <algorithm>
#include <cmath>

namespace omni {

int window_points(const DopplerOptions& options) {
  const double half = std::floor(0.5 * options.track_window_m / options.accumulation_distance_m + 0.5);
  return 2 * std::max(1, static_cast<int>(half)) + 1;
}

Detection fit_window(const std::deque<TrackPoint>& window, DoaSums* doa) {
  const std::size_t n = window.size();
  const TrackPoint& centre = window[n / 2];
  // Least squares range = a + b (s - s_c), centred on the middle point's mileage.
  double sw = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  if (doa) *doa = DoaSums{};
  for (const TrackPoint& tp : window) {
    if (doa) {
      doa->cross += tp.peak.doa_cross;
      doa->cross_abs += tp.peak.doa_cross_abs;
      doa->cross_el += tp.peak.doa_cross_el;
      doa->cross_el_abs += tp.peak.doa_cross_el_abs;
    }
    const double x = tp.mileage_m - centre.mileage_m;
    const double y = tp.peak.range_m;
    sw += 1.0;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double denom = sw * sxx - sx * sx;
  const double slope = denom > 0.0 ? (sw * sxy - sx * sy) / denom : 0.0;
  const double intercept = (sy - slope * sx) / sw;

  double sse = 0.0;
  for (const TrackPoint& tp : window) {
    const double e = tp.peak.range_m - (intercept + slope * (tp.mileage_m - centre.mileage_m));
    sse += e * e;
  }

  Detection d;
  d.fit_rms_m = std::sqrt(sse / sw);
  // Standard error of the slope: residual variance over the n - 2 degrees of freedom / Sxx.
  const double sxx_centred = sxx - sx * sx / sw;
  if (sw > 2.0 && sxx_centred > 0.0) d.ratio_sigma = std::sqrt(sse / (sw - 2.0) / sxx_centred);
  d.stamp_s = centre.stamp_s;
  d.range_m = intercept;
  d.ratio = -slope;
  d.height = centre.peak.height;
  d.fwhm_m = centre.peak.fwhm_m;
  d.snr_db = centre.peak.snr_db;
  d.p_world_radar = centre.p_world_radar;
  d.q_world_radar = centre.q_world_radar;
  const Vec3 step = window.back().p_world_radar - window.front().p_world_radar;
  const double step_norm = step.norm();
  d.v_dir_world = step_norm > 0.0 ? Vec3(step / step_norm) : Vec3(centre.q_world_radar * Vec3::UnitX());
  return d;
}

bool within_search_area(const Peak& head, const Peak& candidate, double travel_m, const DopplerOptions& options) {
  if (std::abs(candidate.range_m - head.range_m) > options.loc_search_area * travel_m) return false;
  const double log_change = std::abs(std::log(candidate.height / head.height));
  return log_change <= options.value_search_area_per_m * travel_m;
}

}  // namespace omni
