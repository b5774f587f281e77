#include "doppler/fmcw_doppler.hpp"

#include <cmath>
#include <limits>

#include "doppler/peaks.hpp"

namespace omni {
namespace {

RangeLine line_of(const std::vector<cfloat>& spectrum, double bin_m) {
  RangeLine line;
  line.bin_m = bin_m;
  line.n_sweeps = 1;
  line.magnitude.resize(spectrum.size());
  for (std::size_t k = 0; k < spectrum.size(); ++k) line.magnitude[k] = std::abs(spectrum[k]);
  return line;
}

// Index of the peak in `peaks` nearest to range_m, or -1.
int nearest(const std::vector<Peak>& peaks, double range_m) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < peaks.size(); ++i) {
    const double d = std::abs(peaks[i].range_m - range_m);
    if (d < best_d) best_d = d, best = static_cast<int>(i);
  }
  return best;
}

}  // namespace

FmcwDopplerParams FmcwDopplerParams::from(const RadarParams& radar, double max_closing_speed_mps) {
  FmcwDopplerParams p;
  p.bandwidth_hz = radar.bandwidth_hz;
  p.t_half_s = 0.5 * radar.t_sweep_s;
  p.wavelength_m = radar.wavelength_m();
  p.max_closing_speed_mps = max_closing_speed_mps;
  return p;
}

double FmcwDopplerParams::shift_m(double closing_speed_mps) const {
  const double f_d = 2.0 * closing_speed_mps / wavelength_m;
  return f_d * kSpeedOfLight_mps * t_half_s / (2.0 * bandwidth_hz);
}

std::vector<FmcwTarget> pair_fmcw_peaks(const std::vector<Peak>& up, const std::vector<Peak>& down,
                                        const FmcwDopplerParams& params, double tolerance_m) {
  std::vector<FmcwTarget> targets;
  const double window_m = 2.0 * params.shift_m(std::abs(params.max_closing_speed_mps)) + tolerance_m;
  for (std::size_t i = 0; i < up.size(); ++i) {
    const int j = nearest(down, up[i].range_m);
    if (j < 0 || nearest(up, down[static_cast<std::size_t>(j)].range_m) != static_cast<int>(i)) continue;
    const Peak& d = down[static_cast<std::size_t>(j)];
    const double split_m = d.range_m - up[i].range_m;  // R_down - R_up = 2 f_D c T_d / (2 B)
    if (std::abs(split_m) > window_m) continue;
    FmcwTarget t;
    t.range_m = 0.5 * (up[i].range_m + d.range_m);
    t.doppler_hz = split_m * params.bandwidth_hz / (kSpeedOfLight_mps * params.t_half_s);
    t.closing_speed_mps = 0.5 * t.doppler_hz * params.wavelength_m;
    t.up = up[i];
    t.down = d;
    targets.push_back(t);
  }
  return targets;
}

std::vector<FmcwTarget> direct_fmcw_doppler(const RangeProfile& profile, const FmcwDopplerParams& params,
                                            const DopplerOptions& options) {
  const std::vector<Peak> up = find_peaks(line_of(profile.rx1_up, profile.bin_m), options);
  const std::vector<Peak> down = find_peaks(line_of(profile.rx1_down, profile.bin_m), options);
  return pair_fmcw_peaks(up, down, params, 0.5 * profile.bin_m);
}

}  // namespace omni
