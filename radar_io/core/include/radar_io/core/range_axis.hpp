#pragma once
// The range axis and window both range transforms share (docs/frames-and-signs.md#signal-model).

#include <cmath>
#include <vector>

#include "radar_io/core/types.hpp"

namespace omni {

// Range per FFT bin of a half sweep of n_half samples: bin k is the beat frequency
// f = k fs / n_half, and R = f c T_d / (2 B) with T_d = t_sweep / 2. Equals
// params.range_resolution_m() when n_half = fs T_d exactly.
inline double range_bin_m(const RadarParams& params, long n_half, double t_sweep_s) {
  const double bin_hz = params.sample_rate_hz / static_cast<double>(n_half);
  return bin_hz * kSpeedOfLight_mps * (0.5 * t_sweep_s) / (2.0 * params.bandwidth_hz);
}

// Bins 0 .. n-1 kept: those at or below max_range_m.
inline int range_bin_count(double max_range_m, double bin_m) {
  return static_cast<int>(max_range_m / bin_m) + 1;
}

// Symmetric Blackman window of n points (Matlab's blackman(n)) at position x in [0, n - 1]:
// 0.42 - 0.5 cos(2 pi x / (n-1)) + 0.08 cos(4 pi x / (n-1)); 0 outside.
inline double blackman_at(double x, long n) {
  if (x < 0.0 || x > static_cast<double>(n - 1)) return 0.0;
  const double u = 2.0 * M_PI * x / static_cast<double>(n - 1);
  return 0.42 - 0.5 * std::cos(u) + 0.08 * std::cos(2.0 * u);
}

// Equivalent noise bandwidth of that window in bins, n sum(w^2) / (sum w)^2 (about 1.727):
// white noise of variance s^2 per sample gives s^2 ENBW / n per window-normalised bin.
inline double blackman_enbw_bins(long n) {
  double s1 = 0.0, s2 = 0.0;
  for (long i = 0; i < n; ++i) {
    const double w = blackman_at(static_cast<double>(i), n);
    s1 += w;
    s2 += w * w;
  }
  return static_cast<double>(n) * s2 / (s1 * s1);
}

// Spectrum of a Blackman window normalised to 1 at 0, delta_bins away from the tone:
// [0.42 sinc(d) + 0.25 (sinc(d-1) + sinc(d+1)) + 0.04 (sinc(d-2) + sinc(d+2))] / 0.42,
// sinc(x) = sin(pi x) / (pi x). Real: the phase reference is the window's centre.
double blackman_kernel(double delta_bins);

}  // namespace omni
