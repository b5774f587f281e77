#pragma once
// Fast range transform straight from the packed bits: the kept band (bins 0 .. n_bins-1, below
// f_max = 74 kHz for 4 m at 5 ms sweeps, 744 kHz at 0.5 ms) is a sliver of the 25 MHz one-bit
// stream, so the stream is decimated before a short FFT. Per sweep:
//   1. decimation by D1 = 8, 16 or 32 in integers, four channels per machine word: the stream
//      filtered with p cascaded boxcars of D1 samples (response B_D1(f)^p, zeros of order p at
//      every multiple of fs / D1, the frequencies that fold onto the band) and kept every D1
//      samples (bit_decimator.hpp: SWAR popcount moments for D1 = 32, p = 2; per-byte tables
//      otherwise);
//   2. per half, the complex baseband is shifted by the band's centre f_c (so the band
//      [0, f_max] of the rising half, or [-f_max, 0] of the falling half, sits around 0 Hz);
//   3. an FIR of a B-spline of order kSplineOrder with knot spacing D = N_r / L samples (a CIC
//      of that order evaluated at exact output times, so that L outputs span the half) and the
//      Blackman window at those times; the FIR's phases lie on a grid of 1 / P sample that
//      holds every output time exactly (P = 1 or 2 when L divides N_r, 6 for 0.5 ms and 2 ms
//      sweeps), capped by the tap table's size for awkward N_r (then 1/204 sample at 0.5 ms);
//   4. an L-point FFT (kissfft) and, per kept bin, division by the window sum and by the
//      droop of stages 1 and 3, B_D1(f)^p * sinc(f_shifted D / fs)^order, and the phase
//      referred to the half's centre as in FullRangeFft.
// Stage 1 is chosen per plan: the first of (D1, p) = (32, 2), (32, 3), (16, 3), (8, 3), (8, 4),
// (8, 5) (cheapest first: the largest decimation, then the fewest table bytes) that keeps
// both of these within their limits at the band edge f_max (the worst kept bin; its aliases
// sit at f_max + k fs / D1, k = 1 .. D1 - 1):
//   - the strongest alias re the band edge <= kMaxStage1AliasDb (-30 dB): white thermal noise
//     and echoes beyond the kept range fold in no more than that;
//   - the second-order sigma-delta's quantisation noise folded into the band-edge bin
//     <= kMaxFoldedNoiseV (50 uV rms, 32 dB below the simulator's 2 mV noise floor per bin).
//     That noise, (1 - z^-1)^2 E with E uniform over the 4.8 V step (1.39 V rms; the
//     simulator's modulator measures ~1.56 V), rises as f^4: with double zeros each alias
//     brings about the band edge's own modulator noise, D1 - 1 of them, and at 0.5 ms sweeps
//     that own noise is already -3 dB re the 2 mV floor. Only higher orders cure it: this is
//     the binding limit for short sweeps, the alias attenuation alone is not.
// Computed for 4 m (n_bins 187), with other stages at the same length for comparison (and, where
// measured, their worst Rx1-Rx2 phase difference from FullRangeFft in the agreement test of
// test_range_fft.cpp, 0.02 rad allowed; the chosen stages give <= 0.006 rad):
//   t_sweep  f_max    stage 1  strongest alias  folded noise  other stages
//   5 ms      74 kHz  (32, 2)  -39 dB           20 uV         -
//   2 ms     186 kHz  (32, 3)  -30 dB           16 uV         (32, 2): -20 dB, 198 uV, 0.020 rad
//   1 ms     372 kHz  (8, 3)   -52 dB           44 uV         (16, 3): -30 dB, 92 uV;
//                                                             (8, 2): -34 dB, 532 uV, 0.045 rad
//   0.5 ms   744 kHz  (8, 5)   -50 dB           38 uV         (8, 4): -40 dB, 128 uV, 0.007 rad;
//                                                             (8, 3): -30 dB, 515 uV, 0.026 rad;
//                                                             (8, 2): -20 dB, 3 mV, 0.18 rad
// Over 0.5 .. 5 ms (4 m): (8, 5) up to 0.6 ms, (8, 4) to 0.95 ms, (8, 3) to 1.15 ms, (16, 3) to
// 1.95 ms, (32, 3) to 3.45 ms, (32, 2) from 3.5 ms; design() reports a plan's figures. Wider
// bands, where even (8, 5) folds in too much (4 m below 0.48 ms, 0.5 ms beyond 4.1 m), take
// the full transform.
// The B-spline's zeros of order kSplineOrder sit on every alias of the band at the FFT's rate,
// so what stage 3 folds in lies >= ~40 dB down.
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

class BitDecimator;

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
  std::unique_ptr<BitDecimator> stage1_;
  long box_ = 0;                      // D1
  int box_shift_ = 0;                 // log2(D1)
  long box_margin_ = 0;               // stage-1 outputs kept before and after a half
  long n_box_ = 0;                    // stage-1 outputs per half buffer
  std::unique_ptr<KissPlan> plan_;
  // FFT input m of a half starting at a multiple of D1 lies at sample
  // D1 (index_[m] + phase_[m] / (D1 P)) + gamma; a half start D1 h + r adds h to the index and
  // r P to the phase (carrying into the index).
  std::vector<long> index_;
  std::vector<int> phase_;
  std::vector<float> weight_;         // per output m: Blackman at its exact time
  std::vector<float> taps_;           // [phase 0 .. D1 P - 1][tap]: B-spline at the stage-1 centres
  std::vector<int> tap_start_;        // per phase: first stage-1 output relative to the index
  std::vector<cfloat> shift_;         // exp(-j 2 pi f_c D1 b / fs), b = 0 .. n_box - 1
  std::vector<cfloat> correction_;    // per kept bin: centring / (window sum * droop)
  std::vector<std::uint64_t> groups_; // stage 1 output for one sweep (+ margins)
  long groups_first_ = 0;             // global stage-1 index of groups_[0]
  std::vector<Quad> shifted_;         // stage 2 output for one half
  std::vector<cfloat> z1_, z2_, spectrum1_, spectrum2_;
};

}  // namespace omni
