#pragma once
// The inner loops of the fast range transform, one table per instruction-set path
// (radar_io/signal/simd_path.hpp). Private. fast_kernels_impl.hpp holds their code, built three
// times: fast_kernels_portable.cpp (baseline flags: the reference), fast_kernels_sse42.cpp
// (-msse4.2) and fast_kernels_avx2.cpp (-mavx2 -mfma), the last two on x86-64 only.

#include <cstdint>

#include "radar_io/signal/simd_path.hpp"

namespace omni::fast_kernels {

// Stage 3's inputs for one half: FFT input m weighs the quads (Rx1 re, im, Rx2 re, im) at
// shifted + 4 * (start_index + index[m] + carry + tap_start[phase]) by taps + phase * taps_stride,
// phase = start_phase + phase_of[m] - carry * steps (carry = 1 when it reached steps).
struct FirArgs {
  const float* shifted = nullptr;  // quads; readable up to taps_stride quads past the last tap
  const float* taps = nullptr;     // [phase][taps_stride], zero beyond `taps`; 8 floats of padding after
  int taps_count = 0;              // T
  int taps_stride = 0;             // T rounded up to even
  const long* index = nullptr;
  const int* phase_of = nullptr;
  const int* tap_start = nullptr;
  const float* weight = nullptr;
  long steps = 0;
  long start_index = 0;
  long start_phase = 0;
  int outputs = 0;      // L
  float* z1 = nullptr;  // re, im per output: Rx1
  float* z2 = nullptr;  // Rx2
};

struct Kernels {
  SimdPath path;
  // Stage 1 (D1 = 32, p = 2, bit_decimator.hpp): out[k] = sum_t c_t (A(w[4k + t]) + B(w[4k + t + 1])),
  // t = 0..6, c = 1 2 3 4 3 2 1, per channel (16-bit lanes). Reads w[0 .. 4 n + 3].
  void (*swar_groups)(const std::uint32_t* w, long n, std::uint64_t* out);
  // Stage 2: quad b = (4.8 / W * lanes of groups[b] - 1.2) rotated by shift[b] (its conjugate when
  // falling), b < n.
  void (*mix)(const std::uint64_t* groups, const float* shift /* re, im per b */, long n, float volts_per_count,
              bool falling, float* quads);
  // Stage 3: the Blackman-weighted B-spline FIR at every output.
  void (*fir)(const FirArgs& args);
};

// The tables of each path (a path the build lacks is not declared callable: see kernels_for).
const Kernels& portable_kernels();
const Kernels& sse42_kernels();
const Kernels& avx2_kernels();

// The table of a concrete path (resolve_simd_path's result).
const Kernels& kernels_for(SimdPath concrete);

}  // namespace omni::fast_kernels
