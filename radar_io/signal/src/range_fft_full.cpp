#include "radar_io/signal/range_fft_full.hpp"

#include <stdexcept>
#include <string>

#include "kiss_plan.hpp"
#include "radar_io/core/range_axis.hpp"

namespace omni {

FullRangeFft::FullRangeFft(long samples_per_half, int n_bins) : n_(samples_per_half), n_bins_(n_bins) {
  if (n_ < 16 || n_bins < 1 || n_bins > n_ / 2)
    throw std::invalid_argument("FullRangeFft: needs >= 16 samples per half and 1 .. N/2 bins (got " +
                                std::to_string(n_) + " samples, " + std::to_string(n_bins) + " bins)");
  plan_ = std::make_unique<KissPlan>(static_cast<int>(n_));
  window_.resize(static_cast<std::size_t>(n_));
  double sum = 0.0;
  for (long i = 0; i < n_; ++i) sum += blackman_at(static_cast<double>(i), n_);
  for (long i = 0; i < n_; ++i)
    window_[static_cast<std::size_t>(i)] = static_cast<float>(blackman_at(static_cast<double>(i), n_) / sum);
  centre_.resize(static_cast<std::size_t>(n_bins_));
  for (int k = 0; k < n_bins_; ++k) {
    const double phase = M_PI * k * static_cast<double>(n_ - 1) / static_cast<double>(n_);
    centre_[static_cast<std::size_t>(k)] =
        cfloat(static_cast<float>(std::cos(phase)), static_cast<float>(std::sin(phase)));
  }
  in_.resize(static_cast<std::size_t>(n_));
  spectrum_.resize(static_cast<std::size_t>(n_));
}

FullRangeFft::~FullRangeFft() = default;
FullRangeFft::FullRangeFft(FullRangeFft&&) noexcept = default;
FullRangeFft& FullRangeFft::operator=(FullRangeFft&&) noexcept = default;

void FullRangeFft::half(std::span<const cfloat> samples, bool falling, std::vector<cfloat>& out) {
  for (std::size_t i = 0; i < in_.size(); ++i) in_[i] = samples[i] * window_[i];
  plan_->forward(in_.data(), spectrum_.data());
  out.resize(static_cast<std::size_t>(n_bins_));
  const auto n = static_cast<std::size_t>(n_);
  for (std::size_t k = 0; k < out.size(); ++k) {
    // Falling half: bin k is frequency -k, i.e. FFT index N - k, with the conjugate centring.
    out[k] = falling ? spectrum_[(n - k) % n] * std::conj(centre_[k]) : spectrum_[k] * centre_[k];
  }
}

void FullRangeFft::transform(const SweepSamples& sweep, RangeProfile& out) {
  if (sweep.samples_per_half != n_)
    throw std::invalid_argument("FullRangeFft: sweep has " + std::to_string(sweep.samples_per_half) +
                                " samples per half, the plan " + std::to_string(n_));
  half(sweep.half(sweep.rx1, false), false, out.rx1_up);
  half(sweep.half(sweep.rx2, false), false, out.rx2_up);
  half(sweep.half(sweep.rx1, true), true, out.rx1_down);
  half(sweep.half(sweep.rx2, true), true, out.rx2_down);
}

}  // namespace omni
