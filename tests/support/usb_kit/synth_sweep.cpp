#include "support/usb_kit/synth_sweep.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include "support/usb_kit/kit_model.hpp"

namespace omni::test {

double beat_frequency_hz(double range_m, double t_sweep_s) {
  constexpr double kC = 299792458.0, kBandwidthHz = 7.0e9;
  return 2.0 * range_m / kC * kBandwidthHz / (t_sweep_s / 2.0);
}

std::vector<std::uint8_t> synth_sweep_bytes(std::size_t bytes, double f_acq_hz, const SynthTone& tone, int acquisition,
                                            int sweep) {
  const std::size_t n = 2 * bytes;  // samples per channel
  const double t_sweep_s = static_cast<double>(n) / f_acq_hz;
  const double f = beat_frequency_hz(tone.range_m, t_sweep_s);
  std::mt19937_64 rng(tone.seed * 1000003u + static_cast<std::uint64_t>(acquisition) * 1009u +
                      static_cast<std::uint64_t>(sweep));
  std::normal_distribution<double> noise(0.0, tone.noise);
  std::vector<std::uint8_t> out(bytes, 0);
  for (std::size_t s = 0; s < n; ++s) {
    const double t = static_cast<double>(s) / f_acq_hz;
    const double sign = s < n / 2 ? 1.0 : -1.0;  // falling half: negative frequency
    const double phase = sign * 2.0 * std::numbers::pi * f * t;
    const double ch[4] = {std::cos(phase), std::sin(phase), std::cos(phase + tone.doa_phase_rad),
                          std::sin(phase + tone.doa_phase_rad)};
    for (int c = 0; c < 4; ++c) {
      const std::size_t byte = 4 * (s / 8) + static_cast<std::size_t>(c);
      if (byte < bytes && ch[c] + noise(rng) > 0.0) out[byte] |= static_cast<std::uint8_t>(0x80u >> (s % 8));
    }
  }
  return out;
}

}  // namespace omni::test
