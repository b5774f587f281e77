#pragma once
// Fast range transform straight from the packed bits: the kept band (bins 0 .. n_bins-1, below
// ~100 kHz for a few metres at 5 ms sweeps) is a sliver of the 25 MHz one-bit stream, so the
// stream is decimated before a short FFT. Per sweep:
//   1. decimation by 32 in integers, four channels per machine word: SWAR popcount moments of
//      each byte give a 15-sample triangle (two cascaded byte popcounts), then [1 2 3 4 3 2 1]
//      over bytes, kept every 4th byte (bit_decimator.hpp); zeros of order >= 2 at every
//      multiple of fs / 32 keep the sigma-delta's MHz noise out of the beat band;
//   2. per half, the complex baseband is shifted by the band's centre f_c (so the band
//      [0, f_max] of the rising half, or [-f_max, 0] of the falling half, sits around 0 Hz);
//   3. an FIR of a B-spline of order kSplineOrder with knot spacing D = N_r / L samples (a CIC
//      of that order evaluated at exact output times, so that L outputs span the half) and the
//      Blackman window at those times;
//   4. an L-point FFT (kissfft) and, per kept bin, division by the window sum and by the
//      droop of stages 1 and 3, H1(f) * sinc(f_shifted D / fs)^order, and the phase referred
//      to the half's centre as in FullRangeFft.
// The B-spline's zeros of order kSplineOrder sit on every alias of the band, so folded-in
// noise and out-of-range echoes lie >= ~40 dB down.
// Bins and their phase convention equal FullRangeFft's; agreement is tested in
// test_range_fft.cpp. Plans are made once; transform() does not allocate.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "radar_io/echo_decoder.hpp"
#include "radar_io/types.hpp"

namespace omni {

class KissPlan;

inline constexpr int kSplineOrder = 4;
inline constexpr double kMaxBandFraction = 0.25;  // kept half-band / FFT output rate

// The decimation a plan chose.
struct FastRangeDesign {
  int fft_size = 0;          // L outputs per half
  double decimation = 0.0;   // D = N_r / L input samples per output
  int taps = 0;              // FIR taps in 16-sample boxcars
  int centre_bin = 0;        // k_c: f_c = k_c fs / N_r
};

class FastRangeFft {
 public:
  // True when decimation serves this band: the kept bins reach at most fs / 256 (well inside
  // stage 1's passband; 4 m at sweeps of 3.8 ms and longer) and each output spans >= 64
  // samples (two stage-1 outputs). RangeProcessor falls back to FullRangeFft otherwise.
  static bool applicable(long samples_per_half, int n_bins);

  // Plan for half sweeps of samples_per_half points keeping n_bins bins. Throws
  // std::invalid_argument when !applicable(samples_per_half, n_bins).
  FastRangeFft(long samples_per_half, int n_bins);
  ~FastRangeFft();
  FastRangeFft(FastRangeFft&&) noexcept;
  FastRangeFft& operator=(FastRangeFft&&) noexcept;

  // The four spectra of the sweep whose rising half starts at sample `sweep_start` of the
  // packed words, of which the first `total_samples` samples are data (the rest is treated as
  // 0 V). Writes out.rx1_up .. rx2_down (n_bins each; bin_m is the caller's).
  void transform(std::span<const std::uint32_t> words, long total_samples, long sweep_start,
                 RangeProfile& out);

  const FastRangeDesign& design() const { return design_; }
  long samples_per_half() const { return n_; }
  int n_bins() const { return n_bins_; }

 private:
  struct alignas(16) Quad {
    float v[4];  // Rx1 re, Rx1 im, Rx2 re, Rx2 im
  };
  void half(long half_start, bool falling, RangeProfile& out);

  long n_;
  int n_bins_;
  FastRangeDesign design_;
  long box_margin_ = 0;               // stage-1 outputs kept before and after a half
  long n_box_ = 0;                    // stage-1 outputs per half buffer
  std::unique_ptr<KissPlan> plan_;
  std::vector<long> offset_;          // per output m: its sample offset from the half start
  std::vector<float> weight_;         // per output m: Blackman at its exact time
  std::vector<float> taps_;           // [phase 0..31][tap]: B-spline at the stage-1 centres
  std::vector<int> tap_start_;        // per phase: first stage-1 output rel. to floor(pos / 32)
  std::vector<cfloat> shift_;         // exp(-j 2 pi f_c 32 b / fs), b = 0 .. n_box - 1
  std::vector<cfloat> correction_;    // per kept bin: centring / (window sum * droop)
  std::vector<std::uint64_t> groups_; // stage 1 output for one sweep (+ margins)
  long groups_first_ = 0;             // global stage-1 index of groups_[0]
  std::vector<std::uint64_t> triangles_;  // stage 1 scratch
  std::vector<Quad> shifted_;         // stage 2 output for one half
  std::vector<cfloat> z1_, z2_, spectrum1_, spectrum2_;
};

}  // namespace omni
