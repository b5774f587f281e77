#pragma once
// Stage 1 of the fast range transform (radar_io/signal/range_fft_fast.hpp): the one-bit stream of all four
// channels decimated by D = 8, 16 or 32 samples with integer arithmetic, four channels per
// machine word (16-bit lanes). Private.
//
// A stage of factor D and order p filters the stream with the discrete B-spline
// h = box_D * ... * box_D (p boxcars of D ones: p (D - 1) + 1 taps summing to W = D^p) and keeps
// every D-th output: z_g, centred at sample D g + gamma, volts = 4.8 z_g / W - 1.2. Its response
// B_D(f / fs)^p, B_D(x) = sin(pi D x) / (D sin(pi x)), has zeros of order p at every multiple of
// fs / D, the frequencies that fold onto the beat band, so that a sigma-delta's noise, strong
// at MHz, folds in only as far as the limits of radar_io/signal/range_fft_fast.hpp allow (the wider the band,
// the higher the order it needs; a plain popcount, first-order zeros, would let it in ~10 dB
// below thermal noise even at 5 ms sweeps). Two ways of computing z_g:
//   - D = 32, p = 2 (long sweeps, the cheapest): per word i (= byte i of every channel) SWAR
//     moments of each byte give a triangle y_i = B8 * B8 (weights 1..8..1 over 15 samples, peak
//     at sample 8 i - 1); the triangles are combined with (1 + z^-1)^2 (1 + z^-2)^2 =
//     [1 2 3 4 3 2 1] and kept every 4th byte: z_g = sum_t c_t y_{4g+3-t}, centre 32 g - 1,
//     W = 1024.
//   - any other (D, p): h spans a window of J whole bytes; per window byte j a 256-entry table
//     maps the byte's value to its weighted count, z_g = sum_j T_j[byte j of the window].

#include <cstdint>
#include <span>
#include <vector>

#include "fast_kernels.hpp"

namespace omni {

class BitDecimator {
 public:
  // Stage of factor_samples (8, 16 or 32) and order (1 .. 5) with factor^order <= 32768 (a lane
  // holds W). Throws std::invalid_argument otherwise. The D = 32, p = 2 stage runs on the
  // kernels' swar_groups (fast_kernels.hpp).
  BitDecimator(int factor_samples, int order, const fast_kernels::Kernels& kernels);

  // z_g for g = first_output .. first_output + out.size() - 1 of the first total_samples samples
  // of `words`, lane c (16 bits) = channel c. An output needing samples outside
  // [0, total_samples) reads zero_volt(). No allocation once called with the same out.size().
  void decimate(std::span<const std::uint32_t> words, long total_samples, long first_output,
                std::span<std::uint64_t> out);

  // Amplitude response of z_g / W at frequency f = x fs, phase referred to the output's centre:
  // B_D(x)^p (real, signed; h is symmetric about its centre).
  double response(double x) const { return response(factor_, order_, x); }
  static double response(int factor_samples, int order, double x);

  int factor() const { return factor_; }
  int order() const { return order_; }
  int weight() const { return weight_; }           // W = D^p
  double centre_offset() const { return gamma_; }  // gamma: z_g is centred at sample D g + gamma
  static double centre_offset(int factor_samples, int order);
  std::uint64_t zero_volt() const;  // W / 4 in every lane: 0 V

 private:
  struct Window {
    int length = 0;   // taps of h
    int bytes = 0;    // J
    int lead_in = 0;  // window samples before h's first tap
    long lead = 0;    // z_g's window starts at byte (D / 8) g - lead
    double gamma = 0.0;
  };
  static Window window(int factor_samples, int order);
  void decimate_by_tables(const std::uint32_t* words, long total_samples, long first_output, long n,
                          std::uint64_t* out) const;

  const fast_kernels::Kernels* kernels_;
  int factor_, order_, weight_;
  double gamma_ = 0.0;
  int window_bytes_ = 0;               // J
  long window_lead_ = 0;               // z_g's window starts at byte (D / 8) g - window_lead_
  std::vector<std::uint16_t> tables_;  // [j * 256 + byte value]: weighted count of window byte j
};

}  // namespace omni
