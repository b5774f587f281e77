#pragma once
// Reference range transform: the slow, obviously correct path (thesis radar_echo2range).
//
// Each half sweep of each receiver is Blackman-windowed over its N_r samples and transformed
// with one full N_r-point FFT (kissfft). Bin k of the rising half is X[k], of the falling half
// X[N_r - k] (the falling half's tone lies at negative frequency), k = 0 .. n_bins - 1. Spectra
// are divided by the window sum, so a tone of complex amplitude A at a bin centre reads A, and
// their phase is referred to the half's centre sample (N_r - 1) / 2 (the convention of
// RangeProfile and sim/profile_render.hpp: a tone's window kernel is then real).

#include <memory>
#include <vector>

#include "radar_io/core/types.hpp"
#include "radar_io/signal/echo_decoder.hpp"

namespace omni {

class KissPlan;

class FullRangeFft {
 public:
  // Plan for half sweeps of samples_per_half (>= 16) points keeping n_bins (1 .. N_r / 2) bins.
  // Throws std::invalid_argument otherwise.
  FullRangeFft(long samples_per_half, int n_bins);
  ~FullRangeFft();
  FullRangeFft(FullRangeFft&&) noexcept;
  FullRangeFft& operator=(FullRangeFft&&) noexcept;

  // The four spectra of one decoded sweep into out.rx1_up .. rx2_down (n_bins each; bin_m is
  // the caller's). Reuses out's storage; no allocation once sized.
  void transform(const SweepSamples& sweep, RangeProfile& out);

  long samples_per_half() const { return n_; }
  int n_bins() const { return n_bins_; }

 private:
  void half(std::span<const cfloat> samples, bool falling, std::vector<cfloat>& out);

  long n_;
  int n_bins_;
  std::unique_ptr<KissPlan> plan_;
  std::vector<float> window_;          // Blackman / sum(Blackman)
  std::vector<cfloat> centre_;         // exp(+j pi k (N-1) / N): phase referred to the centre
  std::vector<cfloat> in_, spectrum_;  // scratch
};

}  // namespace omni
