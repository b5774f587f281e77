#include "sim/raw_sim.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "radar_io/core/range_axis.hpp"

namespace omni {
namespace {

constexpr float kMid_v = 1.2f, kHalfScale_v = 2.4f;  // ADC full scale [-1.2, 3.6] V
constexpr float kS1Limit = 8.0f, kS2Limit = 16.0f;   // integrator clamps (overload recovery)

}  // namespace

RawEchoRenderer::RawEchoRenderer(const RadarParams& params, const SimOptions& sim) : params_(params), sim_(sim) {
  n_sweep_ = std::lround(params.sample_rate_hz * params.t_sweep_s);
  n_half_ = n_sweep_ / 2;
  if (n_sweep_ < 64) throw std::invalid_argument("raw simulation: fewer than 64 samples per sweep");
  if (sim.noise_v < 0.0) throw std::invalid_argument("sim.noise_v must be >= 0");
  if (!(sim.raw_crosstalk_v >= -1.2 && sim.raw_crosstalk_v <= 3.6))
    throw std::invalid_argument("sim.raw_crosstalk_v must lie in the ADC's full scale [-1.2, 3.6] V");
  noise_channel_v_ = sim.noise_v * std::sqrt(static_cast<double>(n_half_) / (2.0 * blackman_enbw_bins(n_half_)));
}

void RawEchoRenderer::modulate(const float (*x)[4], int count, long first_sample, std::uint32_t* words) {
  float s1[4], s2[4];
  std::copy(s1_, s1_ + 4, s1);
  std::copy(s2_, s2_ + 4, s2);
  long clipped = 0;
  for (int j = 0; j < count; ++j) {
    const long n = first_sample + j;
    const int shift = 7 - static_cast<int>(n & 7);
    std::uint32_t bits = 0;
    for (int c = 0; c < 4; ++c) {
      // min / max rather than branches: the four channels then run as one vector.
      const float u0 = (x[j][c] - kMid_v) * (1.0f / kHalfScale_v);
      clipped += static_cast<long>((u0 > 1.0f) | (u0 < -1.0f));
      const float u = std::max(-1.0f, std::min(1.0f, u0));
      const bool one = s2[c] >= 0.0f;
      const float y = static_cast<float>(2 * static_cast<int>(one) - 1);
      const float next1 = std::max(-kS1Limit, std::min(kS1Limit, s1[c] + u - y));
      s2[c] = std::max(-kS2Limit, std::min(kS2Limit, s2[c] + s1[c] - 2.0f * y));
      s1[c] = next1;
      bits |= static_cast<std::uint32_t>(one) << (8 * c + shift);
    }
    words[n >> 3] |= bits;
  }
  std::copy(s1, s1 + 4, s1_);
  std::copy(s2, s2 + 4, s2_);
  counts_.clipped += clipped;
  counts_.samples += 4L * count;
}

void RawEchoRenderer::half(const std::vector<Tone>& tones, long first_sample, std::mt19937_64& rng,
                           std::uint32_t* words) {
  const std::size_t n_tones = (tones.size() + 3) & ~std::size_t{3};
  for (auto* v : {&p1r_, &p1i_, &p2r_, &p2i_, &rr_, &ri_}) v->assign(n_tones, 0.0f);
  const double centre = 0.5 * static_cast<double>(n_half_ - 1);
  const auto dc = static_cast<float>(sim_.raw_crosstalk_v);
  const auto noise_scale = static_cast<float>(noise_channel_v_ * std::sqrt(12.0) / 65536.0);
  for (std::size_t t = 0; t < tones.size(); ++t) {
    const double w = 2.0 * M_PI * tones[t].freq_hz / params_.sample_rate_hz;
    rr_[t] = static_cast<float>(std::cos(w));
    ri_[t] = static_cast<float>(std::sin(w));
  }
  float* p1r = p1r_.data();
  float* p1i = p1i_.data();
  float* p2r = p2r_.data();
  float* p2i = p2i_.data();
  const float* rr = rr_.data();
  const float* ri = ri_.data();
  float x[kPhasorBlock][4];
  for (long n0 = 0; n0 < n_half_; n0 += kPhasorBlock) {
    // Exact phasors at the block start; +2: the modulator's output lags its input by 2 samples.
    for (std::size_t t = 0; t < tones.size(); ++t) {
      const double phase =
          2.0 * M_PI * tones[t].freq_hz * (static_cast<double>(n0 + 2) - centre) / params_.sample_rate_hz;
      const std::complex<double> rot = std::polar(1.0, phase);
      const std::complex<double> q1 = tones[t].a1 * rot, q2 = tones[t].a2 * rot;
      p1r[t] = static_cast<float>(q1.real());
      p1i[t] = static_cast<float>(q1.imag());
      p2r[t] = static_cast<float>(q2.real());
      p2i[t] = static_cast<float>(q2.imag());
    }
    const int count = static_cast<int>(std::min<long>(kPhasorBlock, n_half_ - n0));
    for (int j = 0; j < count; ++j) {
      // Four partial sums per output, so that the sum over tones vectorises.
      float s[4][4] = {};
      for (std::size_t t = 0; t < n_tones; t += 4)
        for (std::size_t l = 0; l < 4; ++l) {
          s[0][l] += p1r[t + l];
          s[1][l] += p1i[t + l];
          s[2][l] += p2r[t + l];
          s[3][l] += p2i[t + l];
        }
      for (std::size_t t = 0; t < n_tones; ++t) {
        const float a = p1r[t] * rr[t] - p1i[t] * ri[t];
        p1i[t] = p1r[t] * ri[t] + p1i[t] * rr[t];
        p1r[t] = a;
        const float b = p2r[t] * rr[t] - p2i[t] * ri[t];
        p2i[t] = p2r[t] * ri[t] + p2i[t] * rr[t];
        p2r[t] = b;
      }
      const std::uint64_t r = rng();
      for (int c = 0; c < 4; ++c)
        x[j][c] = dc + (s[c][0] + s[c][1]) + (s[c][2] + s[c][3]) +
                  noise_scale * (static_cast<float>((r >> (16 * c)) & 0xFFFFu) + 0.5f - 32768.0f);
    }
    modulate(x, count, first_sample + n0, words);
  }
}

void RawEchoRenderer::render(const std::vector<Echo>& echoes, double stamp_s, std::mt19937_64& rng, RadarEcho& out) {
  const double lambda_m = params_.wavelength_m();
  const double t_half_s = 0.5 * params_.t_sweep_s;
  const double hz_per_m = 2.0 * params_.bandwidth_hz / (kSpeedOfLight_mps * t_half_s);  // f_R / R
  const auto carrier = [&](double range_m) { return std::polar(1.0, -4.0 * M_PI * range_m / lambda_m); };
  up_.clear();
  down_.clear();
  for (const Echo& e : echoes) {
    const double f_r = hz_per_m * e.range_m;
    const double f_d = 2.0 * e.closing_speed_mps / lambda_m;
    const std::complex<double> a1 = e.amplitude_v * carrier(e.range_m);
    const double u_y = std::sin(e.azimuth_rad) * std::cos(e.elevation_rad);
    const std::complex<double> a2 = a1 * std::polar(1.0, -2.0 * M_PI * params_.rx_spacing_m * u_y / lambda_m);
    up_.push_back({f_r - f_d, a1, a2});
    down_.push_back({-(f_r + f_d), a1, a2});
  }
  const std::complex<double> body = sim_.body_echo_v * carrier(sim_.body_echo_range_m);
  up_.push_back({hz_per_m * sim_.body_echo_range_m, body, body});
  down_.push_back({-hz_per_m * sim_.body_echo_range_m, body, body});

  out.stamp_s = stamp_s;
  out.n_sweeps = 1;
  out.t_sweep_s = params_.t_sweep_s;
  out.packed_echo.assign(static_cast<std::size_t>((n_sweep_ + 7) / 8), 0u);
  std::uint32_t* words = out.packed_echo.data();
  half(up_, 0, rng, words);
  half(down_, n_half_, rng, words);
  if (n_sweep_ > 2 * n_half_) {  // odd N_s: the one sample after the falling half
    const auto dc = static_cast<float>(sim_.raw_crosstalk_v);
    const float x[1][4] = {{dc, dc, dc, dc}};
    modulate(x, 1, 2 * n_half_, words);
  }
}

}  // namespace omni
