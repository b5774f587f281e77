#pragma once
// Raw-level simulation: one sweep's four beat signals, each quantised to one bit by its own
// second-order sigma-delta modulator and packed as the RIC60A packs them (docs/data-formats.md#packed-echo-layout,
// docs/frames-and-signs.md#signal-model).
//
// Per half sweep of N_r samples, centre n_c = (N_r - 1) / 2, every echo is a complex tone
// S(n) = A exp(j 2 pi f (n - n_c) / fs) with f = +(f_R - f_D) rising, -(f_R + f_D) falling
// (f_R = 2 R B / (c T_d), f_D = 2 v_r / lambda) and A = amplitude_v exp(-j 4 pi R / lambda) in
// Rx1, A exp(-j 2 pi d u_y / lambda) in Rx2: the tones render_clean_profile draws, so both
// simulator levels agree on every echo. Plus the body echo (a tone at body_echo_range_m in
// both receivers), the transmit crosstalk (a DC of raw_crosstalk_v on each of I and Q) and
// thermal noise, white with std noise_v sqrt(N_r / (2 ENBW)) per real channel so that a
// Blackman-windowed bin holds E|n|^2 = noise_v^2 as at the profile level. The noise is drawn
// uniform with that variance: a bin sums thousands of samples, so it is Gaussian either way.
//
// Modulator, per channel, input u = (x - 1.2) / 2.4 (full scale [-1.2, 3.6] V -> [-1, 1]),
// output y = +-1 (bit 1 / 0, decoded as 3.6 / -1.2 V):
//   y[n] = sign(s2[n]),  s1[n+1] = s1[n] + u[n] - y[n],  s2[n+1] = s2[n] + s1[n] - 2 y[n],
// so Y = z^-2 U + (1 - z^-1)^2 E: quantisation noise is pushed far above the beat band. The
// input is fed two samples early to cancel the z^-2. Inputs beyond full scale are clipped and
// counted; the integrators are clamped so that an overload recovers. The modulators' state
// carries over from one sweep to the next. Tones advance by a recursive phasor rotation per
// sample, restarted from an exact phasor every kPhasorBlock samples.

#include <complex>
#include <cstdint>
#include <random>
#include <vector>

#include "radar_io/core/radar_echo.hpp"
#include "radar_io/core/types.hpp"
#include "sim/echo_model.hpp"
#include "sim/options.hpp"

namespace omni {

inline constexpr int kPhasorBlock = 256;

struct RawSimCounts {
  long samples = 0;  // channel samples rendered
  long clipped = 0;  // of which beyond the ADC's full scale
};

class RawEchoRenderer {
 public:
  // N_s = round(fs t_sweep) samples per sweep. Throws std::invalid_argument for fewer than 64
  // samples per sweep, a negative noise_v or a crosstalk DC outside the full scale.
  RawEchoRenderer(const RadarParams& params, const SimOptions& sim);

  // One message holding one sweep stamped stamp_s: out.packed_echo gets ceil(N_s / 8) words
  // (reusing its storage), ric_config is left as it is. Noise is drawn from `rng`.
  void render(const std::vector<Echo>& echoes, double stamp_s, std::mt19937_64& rng, RadarEcho& out);

  const RawSimCounts& counts() const { return counts_; }
  long samples_per_sweep() const { return n_sweep_; }
  double noise_per_channel_v() const { return noise_channel_v_; }

 private:
  struct Tone {
    double freq_hz = 0.0;
    std::complex<double> a1, a2;  // complex amplitude at the half's centre, Rx1 and Rx2
  };
  void half(const std::vector<Tone>& tones, long first_sample, std::mt19937_64& rng, std::uint32_t* words);
  // Runs the four modulators over count samples (x[j][c]: channel c of sample first_sample + j).
  void modulate(const float (*x)[4], int count, long first_sample, std::uint32_t* words);

  RadarParams params_;
  SimOptions sim_;
  long n_sweep_ = 0, n_half_ = 0;
  double noise_channel_v_ = 0.0;
  std::vector<Tone> up_, down_;
  // Per-block scratch of the phasor recursion (tones padded to a multiple of 4).
  std::vector<float> p1r_, p1i_, p2r_, p2i_, rr_, ri_;
  float s1_[4] = {0, 0, 0, 0}, s2_[4] = {0, 0, 0, 0};  // modulator integrators
  RawSimCounts counts_;
};

}  // namespace omni
