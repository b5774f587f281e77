#include "radar_io/range_fft_fast.hpp"

#include <kiss_fft.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "bit_decimator.hpp"
#include "kiss_plan.hpp"
#include "radar_io/range_axis.hpp"

namespace omni {
namespace {

constexpr long kBox = kGroupSamples;  // samples per stage-1 output

// Four floats as one SIMD register (GCC / Clang vector extension): Rx1 re, im, Rx2 re, im.
using V4 = float __attribute__((vector_size(16)));
inline V4 load(const void* p) {
  V4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
constexpr double kMinDecimation = 64.0;

double sinc(double x) { return std::abs(x) < 1e-12 ? 1.0 : std::sin(M_PI * x) / (M_PI * x); }

// Centred B-spline of order k (degree k - 1): support [-k/2, k/2], unit integral.
double bspline(int k, double x) {
  double sum = 0.0, binom = 1.0, fact = 1.0;
  for (int i = 2; i < k; ++i) fact *= i;
  for (int j = 0; j <= k; ++j) {
    const double u = x + 0.5 * k - j;
    if (u > 0.0) sum += ((j % 2) ? -binom : binom) * std::pow(u, k - 1);
    binom = binom * (k - j) / (j + 1);
  }
  return std::max(0.0, sum / fact);
}

bool only_small_factors(int n) {
  for (int p : {2, 3, 5})
    while (n % p == 0) n /= p;
  return n == 1;
}

// FFT size: the smallest 2^a 3^b 5^c >= l_min that divides n_half (exact output times), else
// the smallest such size.
int choose_fft_size(long n_half, int l_min) {
  for (int l = l_min; l <= 2 * l_min; ++l)
    if (only_small_factors(l) && n_half % l == 0 && static_cast<double>(n_half) / l >= kMinDecimation) return l;
  return kiss_fft_next_fast_size(l_min);
}

FastRangeDesign design_for(long n_half, int n_bins) {
  FastRangeDesign d;
  d.centre_bin = (n_bins - 1) / 2;
  const int half_width = n_bins - 1 - d.centre_bin;
  d.fft_size = choose_fft_size(n_half, std::max(8, static_cast<int>(std::ceil(half_width / kMaxBandFraction))));
  d.decimation = static_cast<double>(n_half) / d.fft_size;
  d.taps = static_cast<int>(kSplineOrder * d.decimation / kBox) + 2;
  return d;
}

}  // namespace

bool FastRangeFft::applicable(long samples_per_half, int n_bins) {
  // The kept band must lie well inside stage 1's passband: f_max <= fs / 256 (= fs / 32 / 8).
  if (n_bins < 1 || samples_per_half < 256 || (n_bins - 1) * 256L > samples_per_half) return false;
  return design_for(samples_per_half, n_bins).decimation >= kMinDecimation;
}

FastRangeFft::FastRangeFft(long samples_per_half, int n_bins) : n_(samples_per_half), n_bins_(n_bins) {
  if (!applicable(n_, n_bins))
    throw std::invalid_argument("FastRangeFft: " + std::to_string(n_bins) + " bins of a " + std::to_string(n_) +
                                "-sample half sweep are too wide a band to decimate (use the full transform)");
  design_ = design_for(n_, n_bins);
  const int L = design_.fft_size;
  const double D = design_.decimation;
  const double support = kSplineOrder * D;  // samples
  const int T = design_.taps;
  plan_ = std::make_unique<KissPlan>(L);

  // Output times: t_m = (m + 0.5) D - 0.5 from the half start, computed at the nearest sample.
  offset_.resize(static_cast<std::size_t>(L));
  weight_.resize(static_cast<std::size_t>(L));
  double weight_sum = 0.0, delay_sum = 0.0;
  for (int m = 0; m < L; ++m) {
    const double t = (m + 0.5) * D - 0.5;
    const long rounded = std::lround(t);
    const double w = blackman_at(t, n_);
    offset_[static_cast<std::size_t>(m)] = rounded;
    weight_[static_cast<std::size_t>(m)] = static_cast<float>(w);
    weight_sum += w;
    delay_sum += w * (static_cast<double>(rounded) - t);
  }
  const double mean_delay = delay_sum / weight_sum;  // 0 when D is an odd integer

  // Taps per output phase r = position mod 32: B-spline at the group centres 32 i - 1.
  taps_.assign(static_cast<std::size_t>(kBox * T), 0.0f);
  tap_start_.resize(static_cast<std::size_t>(kBox));
  for (int r = 0; r < kBox; ++r) {
    const int first = static_cast<int>(std::floor((r + 1.0 - 0.5 * support) / kBox)) + 1;
    tap_start_[static_cast<std::size_t>(r)] = first;
    for (int t = 0; t < T; ++t) {
      const double tau = kBox * (first + t) - 1.0 - r;
      taps_[static_cast<std::size_t>(r * T + t)] = static_cast<float>(kBox * bspline(kSplineOrder, tau / D) / D);
    }
  }
  box_margin_ = static_cast<long>(std::ceil(0.5 * support / kBox)) + 3;
  n_box_ = n_ / kBox + 2 * box_margin_ + 4;
  for (long s0 = 0; s0 < kBox; ++s0) {  // every alignment of a half start: taps stay in the buffer
    for (int m = 0; m < L; ++m) {
      const long a = s0 + offset_[static_cast<std::size_t>(m)];
      const long first = a / kBox + tap_start_[static_cast<std::size_t>(a % kBox)] + box_margin_;
      if (first < 0 || first + T > n_box_) throw std::logic_error("FastRangeFft: FIR taps outside the buffer");
    }
  }

  const double fc = static_cast<double>(design_.centre_bin) / static_cast<double>(n_);  // f_c / fs
  shift_.resize(static_cast<std::size_t>(n_box_));
  for (long b = 0; b < n_box_; ++b) {
    const double phase = -2.0 * M_PI * fc * static_cast<double>(kBox * b);
    shift_[static_cast<std::size_t>(b)] = cfloat(static_cast<float>(std::cos(phase)), static_cast<float>(std::sin(phase)));
  }
  correction_.resize(static_cast<std::size_t>(n_bins_));
  for (int k = 0; k < n_bins_; ++k) {
    const int q = k - design_.centre_bin;  // shifted bin of the rising half
    const double droop = group_response(static_cast<double>(k) / static_cast<double>(n_)) *
                         std::pow(sinc(q * D / static_cast<double>(n_)), kSplineOrder);
    const double phase = M_PI * q * (L - 1.0) / L - 2.0 * M_PI * q * mean_delay / static_cast<double>(n_);
    correction_[static_cast<std::size_t>(k)] = std::polar(static_cast<float>(1.0 / (weight_sum * droop)), static_cast<float>(phase));
  }
  groups_.resize(static_cast<std::size_t>(2 * n_ / kBox + 2 * box_margin_ + 8));
  shifted_.resize(static_cast<std::size_t>(n_box_));
  for (auto* v : {&z1_, &z2_, &spectrum1_, &spectrum2_}) v->resize(static_cast<std::size_t>(L));
}

FastRangeFft::~FastRangeFft() = default;
FastRangeFft::FastRangeFft(FastRangeFft&&) noexcept = default;
FastRangeFft& FastRangeFft::operator=(FastRangeFft&&) noexcept = default;

void FastRangeFft::half(long half_start, bool falling, RangeProfile& out) {
  const int L = design_.fft_size;
  const int T = design_.taps;
  const long i0 = half_start / kBox - box_margin_;  // global boxcar index of shifted_[0]
  // Stage 2: volts of the stage-1 outputs, shifted by -f_c (rising) or +f_c (falling).
  const std::uint64_t* groups = groups_.data() + (i0 - groups_first_);
  constexpr float kVoltsPerCount = 4.8f / kGroupWeight;
  for (long b = 0; b < n_box_; ++b) {
    const std::uint64_t c = groups[b];
    const auto lane = [c](int l) { return static_cast<float>(static_cast<std::int32_t>((c >> (16 * l)) & 0xFFFFu)); };
    const V4 v = V4{lane(0), lane(1), lane(2), lane(3)} * kVoltsPerCount - 1.2f;  // I1 Q1 I2 Q2
    const float sr = shift_[static_cast<std::size_t>(b)].real();
    const float si = falling ? -shift_[static_cast<std::size_t>(b)].imag() : shift_[static_cast<std::size_t>(b)].imag();
    // (I + jQ)(sr + j si) for both receivers at once.
    const V4 swapped = __builtin_shufflevector(v, v, 1, 0, 3, 2);
    const V4 rotated = v * sr + swapped * V4{-si, si, -si, si};
    std::memcpy(&shifted_[static_cast<std::size_t>(b)], &rotated, sizeof rotated);
  }
  // Stage 3: B-spline FIR at each output time, Blackman-weighted.
  for (int m = 0; m < L; ++m) {
    const long a = half_start + offset_[static_cast<std::size_t>(m)];
    const long r = a & (kBox - 1);
    const float* c = taps_.data() + r * T;
    const Quad* x = shifted_.data() + (a / kBox + tap_start_[static_cast<std::size_t>(r)] - i0);
    V4 acc = {0.0f, 0.0f, 0.0f, 0.0f};
    for (int t = 0; t < T; ++t) acc += c[t] * load(&x[t]);
    acc *= weight_[static_cast<std::size_t>(m)];
    z1_[static_cast<std::size_t>(m)] = cfloat(acc[0], acc[1]);
    z2_[static_cast<std::size_t>(m)] = cfloat(acc[2], acc[3]);
  }
  plan_->forward(z1_.data(), spectrum1_.data());
  plan_->forward(z2_.data(), spectrum2_.data());
  // Stage 4: kept bins, corrected. gamma undoes the shift's phase origin (boxcar i0, not the
  // half's centre).
  const double sigma = falling ? -1.0 : 1.0;
  const double centre = static_cast<double>(half_start) + 0.5 * static_cast<double>(n_ - 1);
  const double fc = static_cast<double>(design_.centre_bin) / static_cast<double>(n_);
  const double origin = static_cast<double>(kBox * i0) - 1.0 - centre;
  const cfloat gamma = std::polar(1.0f, static_cast<float>(-2.0 * M_PI * sigma * fc * origin));
  std::vector<cfloat>& o1 = falling ? out.rx1_down : out.rx1_up;
  std::vector<cfloat>& o2 = falling ? out.rx2_down : out.rx2_up;
  o1.resize(static_cast<std::size_t>(n_bins_));
  o2.resize(static_cast<std::size_t>(n_bins_));
  for (int k = 0; k < n_bins_; ++k) {
    const int q = falling ? design_.centre_bin - k : k - design_.centre_bin;
    const auto idx = static_cast<std::size_t>((q + L) % L);
    const cfloat corr = gamma * (falling ? std::conj(correction_[static_cast<std::size_t>(k)])
                                         : correction_[static_cast<std::size_t>(k)]);
    o1[static_cast<std::size_t>(k)] = spectrum1_[idx] * corr;
    o2[static_cast<std::size_t>(k)] = spectrum2_[idx] * corr;
  }
}

void FastRangeFft::transform(std::span<const std::uint32_t> words, long total_samples, long sweep_start,
                             RangeProfile& out) {
  if (sweep_start < 0 || sweep_start + 2 * n_ > total_samples || total_samples > 8 * static_cast<long>(words.size()))
    throw std::invalid_argument("FastRangeFft: sweep at sample " + std::to_string(sweep_start) +
                                " does not lie within the " + std::to_string(total_samples) + " data samples");
  groups_first_ = sweep_start / kBox - box_margin_;
  decimate_groups(words, total_samples, groups_first_, groups_, triangles_);
  half(sweep_start, false, out);
  half(sweep_start + n_, true, out);
}

}  // namespace omni
