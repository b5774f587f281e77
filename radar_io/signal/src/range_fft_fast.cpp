#include "radar_io/signal/range_fft_fast.hpp"

#include <kiss_fft.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>

#include "bit_decimator.hpp"
#include "fast_kernels.hpp"
#include "kiss_plan.hpp"
#include "radar_io/core/range_axis.hpp"

namespace omni {
namespace {

// Stage-1 designs (D1, p), cheapest first.
struct Stage1Choice {
  int factor, order;
};
constexpr Stage1Choice kStage1Choices[] = {{32, 2}, {32, 3}, {16, 3}, {8, 3}, {8, 4}, {8, 5}};

// Quantisation error of the one-bit modulator: uniform over its 4.8 V step.
constexpr double kModulatorErrorRmsV = 4.8 / 3.4641016151377544;  // 4.8 / sqrt(12)
constexpr double kBlackmanEnbwBins = 1.7268;
constexpr int kMaxTapTable = 16384;  // floats

double sinc(double x) {
  return std::abs(x) < 1e-12 ? 1.0 : std::sin(M_PI * x) / (M_PI * x);
}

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

int spline_taps(double decimation, int factor) {
  return static_cast<int>(kSplineOrder * decimation / factor) + 2;
}

// Steps per sample of the grid the output times t_m = (m + 0.5) D - 0.5 (D = n_half / L) and
// stage 1's centre offset gamma (a multiple of 1/2) lie on: the smallest P with every t_m P and
// gamma P whole, which makes the FIR's phases exact. At most max_steps (then times are rounded
// to 1 / max_steps of a sample).
int time_steps(long n_half, int fft_size, double gamma, int max_steps) {
  const long long n = n_half, l = fft_size, twice_gamma = std::llround(2.0 * gamma);
  for (long long p = 1; p < max_steps; ++p) {
    // t_0 P and t_1 P whole <=> P (N - L) and P (3 N - L) divisible by 2 L; then every t_m P is.
    if ((p * (n - l)) % (2 * l) == 0 && (p * (3 * n - l)) % (2 * l) == 0 && (p * twice_gamma) % 2 == 0)
      return static_cast<int>(p);
  }
  return max_steps;
}

// The largest time grid the tap table [D1 P phases][taps] may take.
int max_time_steps(int factor, int taps) {
  return std::max(1, kMaxTapTable / (factor * taps));
}

// FFT size L and its stage 3: the smallest 2^a 3^b 5^c in [l_min, 2 l_min] with at least 2 D1
// samples per output whose time grid P is exact (not capped): the FFTs are the largest part of
// the transform's time and kissfft's time grows with L (500 points take 1.4 times as long as
// 375), while the FIR's work (L outputs of T ~ 4 D / D1 taps) hardly depends on L. When every
// such size needs a capped grid, the one with the coarsest grid, the smallest of those; the
// smallest such size when none has 2 D1 samples per output.
void choose_fft_size(long n_half, int l_min, int factor, double gamma, FastRangeDesign& d) {
  d.fft_size = 0;
  bool exact = false;
  for (int l = l_min; l <= 2 * l_min && !exact; ++l) {
    const double decimation = static_cast<double>(n_half) / l;
    if (!only_small_factors(l) || decimation < 2.0 * factor) continue;
    const int taps = spline_taps(decimation, factor);
    const int cap = max_time_steps(factor, taps);
    const int steps = time_steps(n_half, l, gamma, cap);
    exact = steps < cap;
    if (d.fft_size == 0 || exact || steps < d.time_steps) {
      d.fft_size = l;
      d.time_steps = steps;
    }
  }
  if (d.fft_size == 0) d.fft_size = kiss_fft_next_fast_size(l_min);
  d.decimation = static_cast<double>(n_half) / d.fft_size;
  d.taps = spline_taps(d.decimation, factor);
  if (d.time_steps == 0) d.time_steps = time_steps(n_half, d.fft_size, gamma, max_time_steps(factor, d.taps));
}

// The two alias figures of stage 1 (D1, p) at the band edge x_edge = f_max / fs for half sweeps of
// n_half samples: the strongest alias f_max + k fs / D1 (k = 1 .. D1 - 1) re the edge, in dB, and
// the rms of second-order modulator noise folded into the edge bin (complex, both I and Q).
void stage1_aliases(int factor, int order, double x_edge, long n_half, double& alias_db, double& folded_v) {
  const double edge = std::abs(BitDecimator::response(factor, order, x_edge));
  double strongest = 0.0, folded = 0.0;
  for (int k = 1; k < factor; ++k) {
    const double x = x_edge + static_cast<double>(k) / factor;
    const double gain = std::abs(BitDecimator::response(factor, order, x)) / edge;
    const double shaping = std::pow(2.0 * std::sin(M_PI * x), 4);  // |1 - z^-1|^4
    strongest = std::max(strongest, gain);
    folded += gain * gain * shaping;
  }
  alias_db = 20.0 * std::log10(strongest);
  folded_v = kModulatorErrorRmsV * std::sqrt(2.0 * folded * kBlackmanEnbwBins / static_cast<double>(n_half));
}

// The first stage-1 choice meeting both alias limits, with its stage 3; nullopt when none does.
std::optional<FastRangeDesign> design_for(long n_half, int n_bins) {
  if (n_bins < 1 || n_half < 256 || n_bins > n_half / 2) return std::nullopt;
  const double x_edge = static_cast<double>(n_bins - 1) / static_cast<double>(n_half);
  for (const Stage1Choice& c : kStage1Choices) {
    FastRangeDesign d;
    d.stage1_factor = c.factor;
    d.stage1_order = c.order;
    stage1_aliases(c.factor, c.order, x_edge, n_half, d.alias_db, d.folded_noise_v);
    if (d.alias_db > kMaxStage1AliasDb || d.folded_noise_v > kMaxFoldedNoiseV) continue;
    d.centre_bin = (n_bins - 1) / 2;
    const int half_width = n_bins - 1 - d.centre_bin;
    choose_fft_size(n_half, std::max(8, static_cast<int>(std::ceil(half_width / kMaxBandFraction))), c.factor,
                    BitDecimator::centre_offset(c.factor, c.order), d);
    if (d.decimation < 2.0 * c.factor) continue;  // each FFT input spans >= 2 stage-1 outputs
    return d;
  }
  return std::nullopt;
}

}  // namespace

bool FastRangeFft::applicable(long samples_per_half, int n_bins) {
  return design_for(samples_per_half, n_bins).has_value();
}

FastRangeFft::FastRangeFft(long samples_per_half, int n_bins, SimdPath simd)
    : n_(samples_per_half), n_bins_(n_bins), kernels_(&fast_kernels::kernels_for(simd)) {
  if (!applicable(n_, n_bins))
    throw std::invalid_argument("FastRangeFft: " + std::to_string(n_bins) + " bins of a " + std::to_string(n_) +
                                "-sample half sweep are too wide a band to decimate (use the full transform)");
  design_ = *design_for(n_, n_bins);
  stage1_ = std::make_unique<BitDecimator>(design_.stage1_factor, design_.stage1_order, *kernels_);
  box_ = design_.stage1_factor;
  box_shift_ = 0;
  while ((1L << box_shift_) < box_) ++box_shift_;
  const double gamma = stage1_->centre_offset();  // stage-1 output i is centred at sample D1 i + gamma
  const int L = design_.fft_size;
  const double D = design_.decimation;
  const double support = kSplineOrder * D;  // samples
  const int T = design_.taps;
  plan_ = std::make_unique<KissPlan>(L);

  // Output times: t_m = (m + 0.5) D - 0.5 from the half start, on the grid of 1 / P sample
  // (exact unless P was capped; the rest is corrected on average by mean_delay).
  const int P = design_.time_steps;
  const long steps = box_ * P;  // FIR phases per stage-1 output
  index_.resize(static_cast<std::size_t>(L));
  phase_.resize(static_cast<std::size_t>(L));
  weight_.resize(static_cast<std::size_t>(L));
  double weight_sum = 0.0, delay_sum = 0.0;
  for (int m = 0; m < L; ++m) {
    const double t = (m + 0.5) * D - 0.5;
    const long grid = std::lround((t - gamma) * P);  // (t - gamma) P, rounded
    const long index = grid >= 0 ? grid / steps : -((-grid + steps - 1) / steps);
    const double w = blackman_at(t, n_);
    index_[static_cast<std::size_t>(m)] = index;
    phase_[static_cast<std::size_t>(m)] = static_cast<int>(grid - index * steps);
    weight_[static_cast<std::size_t>(m)] = static_cast<float>(w);
    weight_sum += w;
    delay_sum += w * (static_cast<double>(grid) / P + gamma - t);
  }
  const double mean_delay = delay_sum / weight_sum;  // 0 unless P was capped

  // Taps per phase f: the FFT input lies f / P samples after stage-1 output i's centre
  // D1 i + gamma; tap j weighs output i + tap_start_[f] + j by the B-spline at its centre.
  const auto box = static_cast<double>(box_);
  taps_stride_ = (T + 1) / 2 * 2;  // the SIMD FIRs take taps in pairs, up to 8 at a time
  taps_.assign(static_cast<std::size_t>(steps * taps_stride_ + 8), 0.0f);
  tap_start_.resize(static_cast<std::size_t>(steps));
  for (long f = 0; f < steps; ++f) {
    const double after = static_cast<double>(f) / P;  // samples after the centre of output i
    const int first = static_cast<int>(std::floor((after - 0.5 * support) / box)) + 1;
    tap_start_[static_cast<std::size_t>(f)] = first;
    for (int t = 0; t < T; ++t) {
      const double tau = box * (first + t) - after;
      taps_[static_cast<std::size_t>(f * taps_stride_ + t)] =
          static_cast<float>(box * bspline(kSplineOrder, tau / D) / D);
    }
  }
  box_margin_ = static_cast<long>(std::ceil((0.5 * support + std::abs(gamma)) / box)) + 3;
  n_box_ = n_ / box_ + 2 * box_margin_ + 4;
  for (long r = 0; r < box_; ++r) {  // every alignment of a half start: taps stay in the buffer
    for (int m = 0; m < L; ++m) {
      long index = index_[static_cast<std::size_t>(m)];
      long phase = phase_[static_cast<std::size_t>(m)] + r * P;
      if (phase >= steps) phase -= steps, ++index;
      const long first = index + tap_start_[static_cast<std::size_t>(phase)] + box_margin_;
      if (first < 0 || first + T > n_box_) throw std::logic_error("FastRangeFft: FIR taps outside the buffer");
    }
  }

  const double fc = static_cast<double>(design_.centre_bin) / static_cast<double>(n_);  // f_c / fs
  shift_.resize(static_cast<std::size_t>(n_box_));
  for (long b = 0; b < n_box_; ++b) {
    const double phase = -2.0 * M_PI * fc * static_cast<double>(box_ * b);
    shift_[static_cast<std::size_t>(b)] =
        cfloat(static_cast<float>(std::cos(phase)), static_cast<float>(std::sin(phase)));
  }
  correction_.resize(static_cast<std::size_t>(n_bins_));
  for (int k = 0; k < n_bins_; ++k) {
    const int q = k - design_.centre_bin;  // shifted bin of the rising half
    const double droop = stage1_->response(static_cast<double>(k) / static_cast<double>(n_)) *
                         std::pow(sinc(q * D / static_cast<double>(n_)), kSplineOrder);
    const double phase = M_PI * q * (L - 1.0) / L - 2.0 * M_PI * q * mean_delay / static_cast<double>(n_);
    correction_[static_cast<std::size_t>(k)] =
        std::polar(static_cast<float>(1.0 / (weight_sum * droop)), static_cast<float>(phase));
  }
  correction_falling_.resize(correction_.size());
  std::transform(correction_.begin(), correction_.end(), correction_falling_.begin(),
                 [](const cfloat& c) { return std::conj(c); });
  for (int falling = 0; falling < 2; ++falling) {
    fft_index_[falling].resize(static_cast<std::size_t>(n_bins_));
    for (int k = 0; k < n_bins_; ++k) {
      const int q = falling ? design_.centre_bin - k : k - design_.centre_bin;
      fft_index_[falling][static_cast<std::size_t>(k)] = (q + L) % L;
    }
  }
  groups_.resize(static_cast<std::size_t>(2 * n_ / box_ + 2 * box_margin_ + 8));
  shifted_.assign(static_cast<std::size_t>(n_box_ + taps_stride_), Quad{});
  for (auto* v : {&z1_, &z2_, &spectrum1_, &spectrum2_}) v->resize(static_cast<std::size_t>(L));
}

FastRangeFft::~FastRangeFft() = default;
SimdPath FastRangeFft::simd_path() const {
  return kernels_->path;
}
FastRangeFft::FastRangeFft(FastRangeFft&&) noexcept = default;
FastRangeFft& FastRangeFft::operator=(FastRangeFft&&) noexcept = default;

void FastRangeFft::half(long half_start, bool falling, RangeProfile& out) {
  const int L = design_.fft_size;
  const int T = design_.taps;
  const long i0 = (half_start >> box_shift_) - box_margin_;  // global stage-1 index of shifted_[0]
  // Stage 2: volts of the stage-1 outputs, shifted by -f_c (rising) or +f_c (falling).
  const std::uint64_t* groups = groups_.data() + (i0 - groups_first_);
  const float volts_per_count = 4.8f / static_cast<float>(stage1_->weight());
  kernels_->mix(groups, reinterpret_cast<const float*>(shift_.data()), n_box_, volts_per_count, falling,
                shifted_.front().v);
  // Stage 3: B-spline FIR at each output time, Blackman-weighted.
  fast_kernels::FirArgs fir;
  fir.shifted = shifted_.front().v;
  fir.taps = taps_.data();
  fir.taps_count = T;
  fir.taps_stride = taps_stride_;
  fir.index = index_.data();
  fir.phase_of = phase_.data();
  fir.tap_start = tap_start_.data();
  fir.weight = weight_.data();
  fir.steps = box_ * design_.time_steps;
  fir.start_index = (half_start >> box_shift_) - i0;  // = box_margin_
  fir.start_phase = (half_start & (box_ - 1)) * design_.time_steps;
  fir.outputs = L;
  fir.z1 = reinterpret_cast<float*>(z1_.data());  // std::complex<float> is two floats, re then im
  fir.z2 = reinterpret_cast<float*>(z2_.data());
  kernels_->fir(fir);
  plan_->forward(z1_.data(), spectrum1_.data());
  plan_->forward(z2_.data(), spectrum2_.data());
  // Stage 4: kept bins, corrected. rephase undoes the shift's phase origin (stage-1 output i0,
  // not the half's centre).
  const double sigma = falling ? -1.0 : 1.0;
  const double centre = static_cast<double>(half_start) + 0.5 * static_cast<double>(n_ - 1);
  const double fc = static_cast<double>(design_.centre_bin) / static_cast<double>(n_);
  const double origin = static_cast<double>(box_ * i0) + stage1_->centre_offset() - centre;
  const cfloat rephase = std::polar(1.0f, static_cast<float>(-2.0 * M_PI * sigma * fc * origin));
  std::vector<cfloat>& o1 = falling ? out.rx1_down : out.rx1_up;
  std::vector<cfloat>& o2 = falling ? out.rx2_down : out.rx2_up;
  o1.resize(static_cast<std::size_t>(n_bins_));
  o2.resize(static_cast<std::size_t>(n_bins_));
  const int* index = fft_index_[falling ? 1 : 0].data();
  const cfloat* correction = (falling ? correction_falling_ : correction_).data();
  // Products written out: std::complex's operator* checks every result for NaN (Annex G).
  const auto times = [](const cfloat& a, const cfloat& b) {
    return cfloat(a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real());
  };
  for (std::size_t k = 0; k < static_cast<std::size_t>(n_bins_); ++k) {
    const cfloat corr = times(rephase, correction[k]);
    const auto idx = static_cast<std::size_t>(index[k]);
    o1[k] = times(spectrum1_[idx], corr);
    o2[k] = times(spectrum2_[idx], corr);
  }
}

void FastRangeFft::transform(std::span<const std::uint32_t> words, long total_samples, long sweep_start,
                             RangeProfile& out) {
  if (sweep_start < 0 || sweep_start + 2 * n_ > total_samples || total_samples > 8 * static_cast<long>(words.size()))
    throw std::invalid_argument("FastRangeFft: sweep at sample " + std::to_string(sweep_start) +
                                " does not lie within the " + std::to_string(total_samples) + " data samples");
  groups_first_ = sweep_start / box_ - box_margin_;
  stage1_->decimate(words, total_samples, groups_first_, groups_);
  half(sweep_start, false, out);
  half(sweep_start + n_, true, out);
}

}  // namespace omni
