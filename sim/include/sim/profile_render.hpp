#pragma once
// Synthetic range profiles: echoes drawn as Blackman-windowed tones, plus the sensor's own
// crosstalk and body echo and complex Gaussian noise (docs/frames-and-signs.md#signal-model).

#include <complex>
#include <random>
#include <vector>

#include "radar_io/core/range_axis.hpp"
#include "radar_io/core/types.hpp"
#include "sim/echo_model.hpp"
#include "sim/options.hpp"

namespace omni {

// Tones are drawn over +-8 bins around their centre (Blackman side lobes there are < -70 dB).
inline constexpr int kToneHalfWidthBins = 8;

// Adds a tone of complex amplitude `amplitude_v` centred at fractional bin `k_center` to the
// bins of `spectrum` within kToneHalfWidthBins.
void add_tone(std::vector<cfloat>& spectrum, double k_center, std::complex<double> amplitude_v);

// The noiseless profile of one sweep: every echo at k = range / bin -+ f_D T_d (rising /
// falling half, f_D = 2 v_r / lambda, T_d = t_sweep / 2) with carrier phase
// exp(-j 4 pi R / lambda) in Rx1 and Rx1 * exp(-j 2 pi d u_y / lambda) in Rx2, where
// u_y = sin(azimuth) cos(elevation) is the line of sight's direction cosine along the sensor's +y
// (= sin(azimuth) in the plane); with sim.receivers == 3 also Rx1 * exp(-j 2 pi d sin(elevation)
// / lambda) in Rx3 (rx3_up / rx3_down); plus crosstalk_v at 0 m and body_echo_v at
// body_echo_range_m in every spectrum. bin_m = params.range_resolution_m(),
// params.n_range_bins() bins.
RangeProfile render_clean_profile(const std::vector<Echo>& echoes, const RadarParams& params, const SimOptions& sim);

// Adds independent complex Gaussian noise with E|n|^2 = noise_v^2 (each of I and Q has std
// noise_v / sqrt(2)) to every bin of the four spectra, then of rx3_up and rx3_down when present,
// drawn in that fixed order from `rng`.
void add_noise(RangeProfile& profile, double noise_v, std::mt19937_64& rng);

}  // namespace omni
