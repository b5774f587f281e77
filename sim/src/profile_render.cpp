#include "sim/profile_render.hpp"

#include <algorithm>
#include <cmath>

namespace omni {

void add_tone(std::vector<cfloat>& spectrum, double k_center, std::complex<double> amplitude_v) {
  const int n = static_cast<int>(spectrum.size());
  const int k_lo = std::max(0, static_cast<int>(std::ceil(k_center - kToneHalfWidthBins)));
  const int k_hi = std::min(n - 1, static_cast<int>(std::floor(k_center + kToneHalfWidthBins)));
  for (int k = k_lo; k <= k_hi; ++k) {
    const std::complex<double> v = amplitude_v * blackman_kernel(k - k_center);
    spectrum[static_cast<std::size_t>(k)] += cfloat(static_cast<float>(v.real()), static_cast<float>(v.imag()));
  }
}

RangeProfile render_clean_profile(const std::vector<Echo>& echoes, const RadarParams& params, const SimOptions& sim) {
  RangeProfile profile;
  profile.bin_m = params.range_resolution_m();
  const auto n = static_cast<std::size_t>(params.n_range_bins());
  for (auto* v : {&profile.rx1_up, &profile.rx2_up, &profile.rx1_down, &profile.rx2_down}) {
    v->assign(n, cfloat(0.0f, 0.0f));
  }
  const bool rx3 = sim.receivers == 3;
  if (rx3) {
    profile.rx3_up.assign(n, cfloat(0.0f, 0.0f));
    profile.rx3_down.assign(n, cfloat(0.0f, 0.0f));
  }
  const double lambda_m = params.wavelength_m();
  const double t_half_s = 0.5 * params.t_sweep_s;
  const auto add_all = [&](double k_up, double k_down, std::complex<double> a1, std::complex<double> a2,
                           std::complex<double> a3) {
    add_tone(profile.rx1_up, k_up, a1);
    add_tone(profile.rx2_up, k_up, a2);
    add_tone(profile.rx1_down, k_down, a1);
    add_tone(profile.rx2_down, k_down, a2);
    if (rx3) {
      add_tone(profile.rx3_up, k_up, a3);
      add_tone(profile.rx3_down, k_down, a3);
    }
  };
  const auto carrier = [&](double range_m) { return std::polar(1.0, -4.0 * M_PI * range_m / lambda_m); };
  for (const Echo& e : echoes) {
    const double k_range = e.range_m / profile.bin_m;
    const double k_doppler = 2.0 * e.closing_speed_mps / lambda_m * t_half_s;  // f_D T_d
    const std::complex<double> a1 = e.amplitude_v * carrier(e.range_m);
    // Path differences d u_y and d u_z: the line of sight's direction cosines along +y and +z.
    const double u_y = std::sin(e.azimuth_rad) * std::cos(e.elevation_rad);
    const std::complex<double> a2 = a1 * std::polar(1.0, -2.0 * M_PI * params.rx_spacing_m * u_y / lambda_m);
    const std::complex<double> a3 =
        a1 * std::polar(1.0, -2.0 * M_PI * params.rx_spacing_m * std::sin(e.elevation_rad) / lambda_m);
    add_all(k_range - k_doppler, k_range + k_doppler, a1, a2, a3);
  }
  const std::complex<double> crosstalk(sim.crosstalk_v, 0.0);
  add_all(0.0, 0.0, crosstalk, crosstalk, crosstalk);
  const double k_body = sim.body_echo_range_m / profile.bin_m;
  const std::complex<double> body = sim.body_echo_v * carrier(sim.body_echo_range_m);
  add_all(k_body, k_body, body, body, body);
  return profile;
}

void add_noise(RangeProfile& profile, double noise_v, std::mt19937_64& rng) {
  if (noise_v <= 0.0) return;
  std::normal_distribution<float> gauss(0.0f, static_cast<float>(noise_v / std::sqrt(2.0)));
  // Rx3 last, so that two-receiver profiles draw exactly the same numbers as before it existed.
  for (auto* v :
       {&profile.rx1_up, &profile.rx2_up, &profile.rx1_down, &profile.rx2_down, &profile.rx3_up, &profile.rx3_down}) {
    for (cfloat& bin : *v) {
      const float re = gauss(rng);  // two statements: argument order would be unspecified
      const float im = gauss(rng);
      bin += cfloat(re, im);
    }
  }
}

}  // namespace omni
