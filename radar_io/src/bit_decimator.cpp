#include "bit_decimator.hpp"

#include <algorithm>
#include <cmath>

namespace omni {
namespace {

constexpr std::uint32_t kM55 = 0x55555555u, kM33 = 0x33333333u, kM0F = 0x0F0F0F0Fu;

// Triangle of byte i-1 (weights k + 1 for sample k, MSB = k 0) and byte i (weights 7 - k),
// per byte lane. With m0 = popcount, m1 = sum k bit_k, A = m0 + m1 and B = 8 m0 - A = 7 m0 - m1:
// y_i = A(byte i-1) + B(byte i), each lane in [0, 64].
inline void weighted_counts(std::uint32_t w, std::uint32_t& a, std::uint32_t& b) {
  const std::uint32_t pairs = w - ((w >> 1) & kM55);          // 2-bit counts of bit pairs
  const std::uint32_t low_pairs = pairs & kM33;                // pairs at k = 2,3 and 6,7
  const std::uint32_t nibbles = low_pairs + ((pairs >> 2) & kM33);
  const std::uint32_t m0 = (nibbles + (nibbles >> 4)) & kM0F;
  const std::uint32_t odd = w & kM55;                          // bits at odd k
  const std::uint32_t odd2 = (odd & kM33) + ((odd >> 2) & kM33);
  const std::uint32_t n_odd = (odd2 + (odd2 >> 4)) & kM0F;     // sum over k of (k & 1)
  const std::uint32_t n_two = (low_pairs + (low_pairs >> 4)) & kM0F;  // of (k & 2) / 2
  const std::uint32_t n_four = nibbles & kM0F;                 // of (k & 4) / 4 (low nibble)
  a = m0 + n_odd + 2 * n_two + 4 * n_four;
  b = 8 * m0 - a;  // >= 0 per lane: m1 <= 7 m0, so no borrow crosses lanes
}

// Byte lanes of a word -> 16-bit lanes of a 64-bit word.
inline std::uint64_t spread(std::uint32_t v) {
  std::uint64_t x = v;
  x = (x | (x << 16)) & 0x0000FFFF0000FFFFull;
  return (x | (x << 8)) & 0x00FF00FF00FF00FFull;
}

// a[j], b[j] of words[first + j], j < n, in 16-bit lanes. No dependence between iterations: vectorises, and
// with AVX2 where the CPU has it (chosen at load time; plain x86-64 otherwise).
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target_clones("avx2", "default")))
#endif
void all_weighted_counts(const std::uint32_t* words, long n, std::uint64_t* a, std::uint64_t* b) {
  for (long j = 0; j < n; ++j) {
    std::uint32_t aj, bj;
    weighted_counts(words[j], aj, bj);
    a[j] = spread(aj);
    b[j] = spread(bj);
  }
}

}  // namespace

void decimate_groups(std::span<const std::uint32_t> words, long total_samples, long first_group,
                     std::span<std::uint64_t> out, std::vector<std::uint64_t>& scratch) {
  const long n = static_cast<long>(out.size());
  // Groups whose 64 samples [32 g - 32, 32 g + 32) are all data.
  const long lo = std::clamp(1 - first_group, 0L, n);
  const long hi = std::clamp((total_samples - 32) / kGroupSamples + 1 - first_group, lo, n);
  std::fill(out.begin(), out.begin() + lo, kGroupZeroVolt);
  std::fill(out.begin() + hi, out.end(), kGroupZeroVolt);
  if (hi <= lo) return;
  // y_i = a_{i-1} + b_i for i = 4 (first_group + lo) - 3 .. 4 (first_group + hi - 1) + 3.
  const long i0 = 4 * (first_group + lo) - 4;  // first word read
  const long count = 4 * (hi - lo) + 4;
  scratch.resize(static_cast<std::size_t>(2 * count));
  std::uint64_t* a = scratch.data();
  std::uint64_t* b = a + count;
  all_weighted_counts(words.data() + i0, count, a, b);
  for (long g = lo; g < hi; ++g, a += 4, b += 4) {
    // y[t] = y_{4g-3+t}, t = 0..6; lanes <= 64 * 16 = 1024 fit 16 bits.
    std::uint64_t y[7];
    for (int t = 0; t < 7; ++t) y[t] = a[t] + b[t + 1];
    out[static_cast<std::size_t>(g)] = (y[0] + y[6]) + 2 * (y[1] + y[5]) + 3 * (y[2] + y[4]) + 4 * y[3];
  }
}

double group_response(double x) {
  const double s = std::sin(M_PI * x);
  const double b8 = std::abs(s) < 1e-15 ? 1.0 : std::sin(8.0 * M_PI * x) / (8.0 * s);
  const double w = 2.0 * M_PI * 8.0 * x;  // byte-rate phase step
  const double c = std::cos(0.5 * w) * std::cos(w);
  return b8 * b8 * c * c;
}

}  // namespace omni
