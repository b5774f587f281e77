#pragma once
// Fast range transform straight from the packed bits (design: docs/fast-range-transform.md): the
// one-bit stream is decimated in integer arithmetic by a cascade of boxcars chosen per plan
// (bit_decimator.hpp), shifted to the band's centre, resampled by a B-spline FIR at exact output
// times with the Blackman window, transformed by a short FFT per half sweep and corrected for the
// droop of both stages. Bins and phase convention equal FullRangeFft's (agreement tested in
// tests/radar_io/signal/test_range_fft.cpp). Plans are made once; transform() does not allocate.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "radar_io/core/types.hpp"
#include "radar_io/signal/echo_decoder.hpp"
#include "radar_io/signal/simd_path.hpp"

namespace omni {

class KissPlan;

class BitDecimator;
namespace fast_kernels {
struct Kernels;
}

inline constexpr int kSplineOrder = 4;
inline constexpr double kMaxBandFraction = 0.25;  // kept half-band / FFT output rate
inline constexpr double kMaxStage1AliasDb = -30.0;
inline constexpr double kMaxFoldedNoiseV = 50e-6;

// The decimation a plan chose.
struct FastRangeDesign {
  int stage1_factor = 0;        // D1 samples per stage-1 output
  int stage1_order = 0;         // p: order of stage 1's zeros at the multiples of fs / D1
  double alias_db = 0.0;        // stage 1's strongest alias of the band edge re the band edge
  double folded_noise_v = 0.0;  // modulator noise folded into the band-edge bin (rms, model)
  int fft_size = 0;             // L outputs per half
  double decimation = 0.0;      // D = N_r / L input samples per output
  int taps = 0;                 // FIR taps (stage-1 outputs per FFT input)
  int time_steps = 0;           // P: FFT input times lie on a grid of 1 / P sample
  int centre_bin = 0;           // k_c: f_c = k_c fs / N_r
};

class FastRangeFft {
 public:
  // True when one of the stage-1 designs above keeps its aliases at the band edge within
  // kMaxStage1AliasDb and kMaxFoldedNoiseV and each FFT input spans >= two stage-1 outputs:
  // for 4 m, sweeps of 0.48 ms and longer (the RDK's shortest, 0.5 ms, serves up to 4.1 m).
  // Wider bands, where even the (8, 5) stage folds in too much modulator noise, are false:
  // RangeProcessor falls back to FullRangeFft.
  static bool applicable(long samples_per_half, int n_bins);

  // Plan for half sweeps of samples_per_half points keeping n_bins bins. Throws
  // std::invalid_argument when !applicable(samples_per_half, n_bins). The inner loops run on
  // resolve_simd_path(simd) (radar_io/signal/simd_path.hpp; throws as it does).
  FastRangeFft(long samples_per_half, int n_bins, SimdPath simd = SimdPath::Auto);
  ~FastRangeFft();
  FastRangeFft(FastRangeFft&&) noexcept;
  FastRangeFft& operator=(FastRangeFft&&) noexcept;

  // The four spectra of the sweep whose rising half starts at sample `sweep_start` of the
  // packed words, of which the first `total_samples` samples are data (the rest is treated as
  // 0 V). Writes out.rx1_up .. rx2_down (n_bins each; bin_m is the caller's).
  void transform(std::span<const std::uint32_t> words, long total_samples, long sweep_start, RangeProfile& out);

  const FastRangeDesign& design() const { return design_; }
  long samples_per_half() const { return n_; }
  int n_bins() const { return n_bins_; }
  // The concrete instruction-set path the inner loops run on.
  SimdPath simd_path() const;

 private:
  struct alignas(16) Quad {
    float v[4];  // Rx1 re, Rx1 im, Rx2 re, Rx2 im
  };
  void half(long half_start, bool falling, RangeProfile& out);

  long n_;
  int n_bins_;
  FastRangeDesign design_;
  std::unique_ptr<BitDecimator> stage1_;
  long box_ = 0;         // D1
  int box_shift_ = 0;    // log2(D1)
  long box_margin_ = 0;  // stage-1 outputs kept before and after a half
  long n_box_ = 0;       // stage-1 outputs per half buffer
  std::unique_ptr<KissPlan> plan_;
  // FFT input m of a half starting at a multiple of D1 lies at sample
  // D1 (index_[m] + phase_[m] / (D1 P)) + gamma; a half start D1 h + r adds h to the index and
  // r P to the phase (carrying into the index).
  std::vector<long> index_;
  std::vector<int> phase_;
  std::vector<float> weight_;  // per output m: Blackman at its exact time
  const fast_kernels::Kernels* kernels_ = nullptr;
  int taps_stride_ = 0;                     // taps rounded up to even (zeros after)
  std::vector<float> taps_;                 // [phase 0 .. D1 P - 1][taps_stride_]: B-spline at the stage-1 centres
  std::vector<int> tap_start_;              // per phase: first stage-1 output relative to the index
  std::vector<cfloat> shift_;               // exp(-j 2 pi f_c D1 b / fs), b = 0 .. n_box - 1
  std::vector<cfloat> correction_;          // per kept bin: centring / (window sum * droop)
  std::vector<cfloat> correction_falling_;  // its conjugate
  std::vector<int> fft_index_[2];           // per kept bin: its FFT index, rising [0] and falling [1] half
  std::vector<std::uint64_t> groups_;       // stage 1 output for one sweep (+ margins)
  long groups_first_ = 0;                   // global stage-1 index of groups_[0]
  std::vector<Quad> shifted_;               // stage 2 output for one half (+ taps_stride_ zero quads)
  std::vector<cfloat> z1_, z2_, spectrum1_, spectrum2_;
};

}  // namespace omni
