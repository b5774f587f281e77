// The fast range transform's inner loops (fast_kernels.hpp), written once and compiled per
// instruction-set path: the including file defines OMNI_FAST_KERNELS_NS and its compiler flags
// decide which branches below exist (__AVX2__, __SSE4_2__; none: the portable reference).
// No include guard: included once per translation unit.

#include <cstdint>
#include <cstring>

#if defined(__SSE4_2__) || defined(__AVX2__)
#include <immintrin.h>
#endif

#include "fast_kernels.hpp"

namespace omni::fast_kernels::OMNI_FAST_KERNELS_NS {
namespace {

constexpr std::uint32_t kM55 = 0x55555555u, kM33 = 0x33333333u, kM0F = 0x0F0F0F0Fu;

// Per byte lane of w (sample k of a byte is bit 7 - k): A = m0 + m1, B = 7 m0 - m1 with
// m0 = popcount, m1 = sum k bit_k (bit_decimator.cpp's triangle halves).
inline void weighted_counts(std::uint32_t w, std::uint32_t& a, std::uint32_t& b) {
  const std::uint32_t pairs = w - ((w >> 1) & kM55);
  const std::uint32_t low_pairs = pairs & kM33;
  const std::uint32_t nibbles = low_pairs + ((pairs >> 2) & kM33);
  const std::uint32_t m0 = (nibbles + (nibbles >> 4)) & kM0F;
  const std::uint32_t odd = w & kM55;
  const std::uint32_t odd2 = (odd & kM33) + ((odd >> 2) & kM33);
  const std::uint32_t n_odd = (odd2 + (odd2 >> 4)) & kM0F;
  const std::uint32_t n_two = (low_pairs + (low_pairs >> 4)) & kM0F;
  const std::uint32_t n_four = nibbles & kM0F;
  a = m0 + n_odd + 2 * n_two + 4 * n_four;
  b = 8 * m0 - a;
}

// Byte lanes -> 16-bit lanes.
inline std::uint64_t spread(std::uint32_t v) {
  std::uint64_t x = v;
  x = (x | (x << 16)) & 0x0000FFFF0000FFFFull;
  return (x | (x << 8)) & 0x00FF00FF00FF00FFull;
}

// One group the portable way.
inline std::uint64_t swar_group(const std::uint32_t* w) {
  std::uint64_t a[8], b[8];
  for (int t = 0; t < 8; ++t) {
    std::uint32_t at, bt;
    weighted_counts(w[t], at, bt);
    a[t] = spread(at);
    b[t] = spread(bt);
  }
  std::uint64_t y[7];
  for (int t = 0; t < 7; ++t) y[t] = a[t] + b[t + 1];
  return (y[0] + y[6]) + 2 * (y[1] + y[5]) + 3 * (y[2] + y[4]) + 4 * y[3];
}

#if defined(__SSE4_2__)
// A and B of a nibble of a byte: high nibble (bits 3..0 = samples 0..3), low nibble (samples 4..7).
constexpr std::int8_t kAHi[16] = {0, 4, 3, 7, 2, 6, 5, 9, 1, 5, 4, 8, 3, 7, 6, 10};
constexpr std::int8_t kALo[16] = {0, 8, 7, 15, 6, 14, 13, 21, 5, 13, 12, 20, 11, 19, 18, 26};
constexpr std::int8_t kBHi[16] = {0, 4, 5, 9, 6, 10, 11, 15, 7, 11, 12, 16, 13, 17, 18, 22};
constexpr std::int8_t kBLo[16] = {0, 0, 1, 1, 2, 2, 3, 3, 3, 3, 4, 4, 5, 5, 6, 6};
// Bytes of four words, word-major -> channel-major (channel c's four words at 4c .. 4c + 3).
constexpr std::int8_t kChannelMajor[16] = {0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15};
#endif

#if defined(__AVX2__)
inline __m256i lut256(const std::int8_t* t) {
  return _mm256_broadcastsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(t)));
}

// y bytes A(x) + B(x1) of eight words.
inline __m256i triangles(__m256i x, __m256i x1, __m256i a_hi, __m256i a_lo, __m256i b_hi, __m256i b_lo) {
  const __m256i nib = _mm256_set1_epi8(0x0F);
  const __m256i a = _mm256_add_epi8(_mm256_shuffle_epi8(a_hi, _mm256_and_si256(_mm256_srli_epi16(x, 4), nib)),
                                    _mm256_shuffle_epi8(a_lo, _mm256_and_si256(x, nib)));
  const __m256i b = _mm256_add_epi8(_mm256_shuffle_epi8(b_hi, _mm256_and_si256(_mm256_srli_epi16(x1, 4), nib)),
                                    _mm256_shuffle_epi8(b_lo, _mm256_and_si256(x1, nib)));
  return _mm256_add_epi8(a, b);
}

void swar_groups(const std::uint32_t* w, long n, std::uint64_t* out) {
  const __m256i a_hi = lut256(kAHi), a_lo = lut256(kALo), b_hi = lut256(kBHi), b_lo = lut256(kBLo);
  const __m256i order = lut256(kChannelMajor);
  const __m256i weights = _mm256_setr_epi8(1, 2, 3, 4, 1, 2, 3, 4, 1, 2, 3, 4, 1, 2, 3, 4,  //
                                           3, 2, 1, 0, 3, 2, 1, 0, 3, 2, 1, 0, 3, 2, 1, 0);
  const __m256i ones = _mm256_set1_epi16(1);
  const auto tri = [&](long q) {  // y bytes of words 4 q .. 4 q + 7 (reads up to word 4 q + 8)
    const std::uint32_t* p = w + 4 * q;
    return triangles(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)),
                     _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + 1)), a_hi, a_lo, b_hi, b_lo);
  };
  long k = 0;
  if (n >= 4) {
    // Two groups per step: group k takes y of words 4k .. 4k + 7 (this step's register), group
    // k + 1 words 4k + 4 .. 4k + 11 (its upper half and the next step's lower half).
    __m256i y = tri(0);
    for (; k + 4 <= n; k += 2) {
      const __m256i y_next = tri(k + 2);
      const __m256i m0 = _mm256_maddubs_epi16(_mm256_shuffle_epi8(y, order), weights);
      const __m256i m1 =
          _mm256_maddubs_epi16(_mm256_shuffle_epi8(_mm256_permute2x128_si256(y, y_next, 0x21), order), weights);
      const __m256i both = _mm256_add_epi16(_mm256_permute2x128_si256(m0, m1, 0x20),   // t 0..3 of k | of k + 1
                                            _mm256_permute2x128_si256(m0, m1, 0x31));  // t 4..7
      const __m256i z = _mm256_madd_epi16(both, ones);                                 // 4 channels | 4 channels
      const __m256i packed = _mm256_permute4x64_epi64(_mm256_packus_epi32(z, z), 0x08);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + k), _mm256_castsi256_si128(packed));
      y = y_next;
    }
  }
  for (; k < n; ++k) out[k] = swar_group(w + 4 * k);
}
#elif defined(__SSE4_2__)
inline __m128i lut128(const std::int8_t* t) {
  return _mm_loadu_si128(reinterpret_cast<const __m128i*>(t));
}

inline __m128i triangles(__m128i x, __m128i x1, __m128i a_hi, __m128i a_lo, __m128i b_hi, __m128i b_lo) {
  const __m128i nib = _mm_set1_epi8(0x0F);
  const __m128i a = _mm_add_epi8(_mm_shuffle_epi8(a_hi, _mm_and_si128(_mm_srli_epi16(x, 4), nib)),
                                 _mm_shuffle_epi8(a_lo, _mm_and_si128(x, nib)));
  const __m128i b = _mm_add_epi8(_mm_shuffle_epi8(b_hi, _mm_and_si128(_mm_srli_epi16(x1, 4), nib)),
                                 _mm_shuffle_epi8(b_lo, _mm_and_si128(x1, nib)));
  return _mm_add_epi8(a, b);
}

void swar_groups(const std::uint32_t* w, long n, std::uint64_t* out) {
  const __m128i a_hi = lut128(kAHi), a_lo = lut128(kALo), b_hi = lut128(kBHi), b_lo = lut128(kBLo);
  const __m128i order = lut128(kChannelMajor);
  const __m128i w_first = _mm_setr_epi8(1, 2, 3, 4, 1, 2, 3, 4, 1, 2, 3, 4, 1, 2, 3, 4);
  const __m128i w_second = _mm_setr_epi8(3, 2, 1, 0, 3, 2, 1, 0, 3, 2, 1, 0, 3, 2, 1, 0);
  const __m128i ones = _mm_set1_epi16(1);
  long k = 0;
  for (; k + 1 < n; ++k) {
    const auto* p = reinterpret_cast<const __m128i*>(w + 4 * k);
    const __m128i x0 = _mm_loadu_si128(p), x1 = _mm_loadu_si128(p + 1);
    const __m128i s0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(w + 4 * k + 1));
    const __m128i s1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(w + 4 * k + 5));
    const __m128i y0 = _mm_shuffle_epi8(triangles(x0, s0, a_hi, a_lo, b_hi, b_lo), order);
    const __m128i y1 = _mm_shuffle_epi8(triangles(x1, s1, a_hi, a_lo, b_hi, b_lo), order);
    const __m128i z =
        _mm_madd_epi16(_mm_add_epi16(_mm_maddubs_epi16(y0, w_first), _mm_maddubs_epi16(y1, w_second)), ones);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out + k), _mm_packus_epi32(z, z));
  }
  for (; k < n; ++k) out[k] = swar_group(w + 4 * k);
}
#else
void swar_groups(const std::uint32_t* w, long n, std::uint64_t* out) {
  for (long k = 0; k < n; ++k) out[k] = swar_group(w + 4 * k);
}
#endif

// Four floats as one register (GCC / Clang vector extension): Rx1 re, im, Rx2 re, im.
using V4 = float __attribute__((vector_size(16)));
inline V4 load4(const float* p) {
  V4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// One quad of stage 2 the portable way.
inline void mix_one(std::uint64_t c, const float* s, float volts_per_count, bool falling, float* quad) {
  const auto lane = [c](int l) { return static_cast<float>(static_cast<std::int32_t>((c >> (16 * l)) & 0xFFFFu)); };
  const V4 v = V4{lane(0), lane(1), lane(2), lane(3)} * volts_per_count - 1.2f;  // I1 Q1 I2 Q2
  const float sr = s[0];
  const float si = falling ? -s[1] : s[1];
  const V4 swapped = __builtin_shufflevector(v, v, 1, 0, 3, 2);
  const V4 rotated = v * sr + swapped * V4{-si, si, -si, si};
  std::memcpy(quad, &rotated, sizeof rotated);
}

#if defined(__AVX2__)
void mix(const std::uint64_t* groups, const float* shift, long n, float volts_per_count, bool falling, float* quads) {
  const __m256 scale = _mm256_set1_ps(volts_per_count), offset = _mm256_set1_ps(-1.2f);
  const __m256 sign = falling ? _mm256_setr_ps(1, -1, 1, -1, 1, -1, 1, -1) : _mm256_setr_ps(-1, 1, -1, 1, -1, 1, -1, 1);
  const __m256i real_idx = _mm256_setr_epi32(0, 0, 0, 0, 2, 2, 2, 2),
                imag_idx = _mm256_setr_epi32(1, 1, 1, 1, 3, 3, 3, 3);
  long b = 0;
  for (; b + 2 <= n; b += 2) {
    const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(groups + b));
    const __m256 v = _mm256_fmadd_ps(_mm256_cvtepi32_ps(_mm256_cvtepu16_epi32(c)), scale, offset);
    const __m256 s = _mm256_castps128_ps256(_mm_loadu_ps(shift + 2 * b));
    const __m256 sr = _mm256_permutevar8x32_ps(s, real_idx);
    const __m256 si = _mm256_mul_ps(_mm256_permutevar8x32_ps(s, imag_idx), sign);
    const __m256 swapped = _mm256_permute_ps(v, 0xB1);
    _mm256_storeu_ps(quads + 4 * b, _mm256_fmadd_ps(v, sr, _mm256_mul_ps(swapped, si)));
  }
  for (; b < n; ++b) mix_one(groups[b], shift + 2 * b, volts_per_count, falling, quads + 4 * b);
}
#else
void mix(const std::uint64_t* groups, const float* shift, long n, float volts_per_count, bool falling, float* quads) {
  for (long b = 0; b < n; ++b) mix_one(groups[b], shift + 2 * b, volts_per_count, falling, quads + 4 * b);
}
#endif

// Stage 3's phase and first quad of output m.
inline void fir_position(const FirArgs& a, int m, long& phase, long& first) {
  const long raw_phase = a.start_phase + a.phase_of[m];
  const long carry = raw_phase >= a.steps ? 1 : 0;  // branch-free: the pattern follows the start
  phase = raw_phase - carry * a.steps;
  first = a.start_index + a.index[m] + carry + a.tap_start[phase];
}

#if defined(__AVX2__)
void fir(const FirArgs& a) {
  // Two taps per register: quads t and t + 1 (one 32-byte load) times (c_t x4, c_t+1 x4).
  const __m256i pair_idx[4] = {_mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1), _mm256_setr_epi32(2, 2, 2, 2, 3, 3, 3, 3),
                               _mm256_setr_epi32(4, 4, 4, 4, 5, 5, 5, 5), _mm256_setr_epi32(6, 6, 6, 6, 7, 7, 7, 7)};
  for (int m = 0; m < a.outputs; ++m) {
    long phase, first;
    fir_position(a, m, phase, first);
    const float* c = a.taps + phase * a.taps_stride;
    const float* x = a.shifted + 4 * first;
    // Four independent sums: the FMA's latency, not its throughput, bounds a tap row this short.
    __m256 acc0 = _mm256_setzero_ps(), acc1 = _mm256_setzero_ps(), acc2 = _mm256_setzero_ps(),
           acc3 = _mm256_setzero_ps();
    int t = 0;
    for (; t + 8 <= a.taps_stride; t += 8) {
      const __m256 c8 = _mm256_loadu_ps(c + t);
      acc0 = _mm256_fmadd_ps(_mm256_permutevar8x32_ps(c8, pair_idx[0]), _mm256_loadu_ps(x + 4 * t), acc0);
      acc1 = _mm256_fmadd_ps(_mm256_permutevar8x32_ps(c8, pair_idx[1]), _mm256_loadu_ps(x + 4 * t + 8), acc1);
      acc2 = _mm256_fmadd_ps(_mm256_permutevar8x32_ps(c8, pair_idx[2]), _mm256_loadu_ps(x + 4 * t + 16), acc2);
      acc3 = _mm256_fmadd_ps(_mm256_permutevar8x32_ps(c8, pair_idx[3]), _mm256_loadu_ps(x + 4 * t + 24), acc3);
    }
    if (t < a.taps_stride) {  // 1 to 3 pairs left; c8 reads into the table's padding
      const __m256 c8 = _mm256_loadu_ps(c + t);
      acc0 = _mm256_fmadd_ps(_mm256_permutevar8x32_ps(c8, pair_idx[0]), _mm256_loadu_ps(x + 4 * t), acc0);
      if (t + 2 < a.taps_stride)
        acc1 = _mm256_fmadd_ps(_mm256_permutevar8x32_ps(c8, pair_idx[1]), _mm256_loadu_ps(x + 4 * t + 8), acc1);
      if (t + 4 < a.taps_stride)
        acc2 = _mm256_fmadd_ps(_mm256_permutevar8x32_ps(c8, pair_idx[2]), _mm256_loadu_ps(x + 4 * t + 16), acc2);
    }
    const __m256 acc = _mm256_add_ps(_mm256_add_ps(acc0, acc1), _mm256_add_ps(acc2, acc3));
    const __m128 sum =
        _mm_mul_ps(_mm_add_ps(_mm256_castps256_ps128(acc), _mm256_extractf128_ps(acc, 1)), _mm_set1_ps(a.weight[m]));
    _mm_storel_pi(reinterpret_cast<__m64*>(a.z1 + 2 * m), sum);
    _mm_storeh_pi(reinterpret_cast<__m64*>(a.z2 + 2 * m), sum);
  }
}
#else
void fir(const FirArgs& a) {
  for (int m = 0; m < a.outputs; ++m) {
    long phase, first;
    fir_position(a, m, phase, first);
    const float* c = a.taps + phase * a.taps_stride;
    const float* x = a.shifted + 4 * first;
    V4 acc = {0.0f, 0.0f, 0.0f, 0.0f};
    for (int t = 0; t < a.taps_count; ++t) acc += c[t] * load4(x + 4 * t);
    acc *= a.weight[m];
    a.z1[2 * m] = acc[0];
    a.z1[2 * m + 1] = acc[1];
    a.z2[2 * m] = acc[2];
    a.z2[2 * m + 1] = acc[3];
  }
}
#endif

}  // namespace

const Kernels& kernels() {
  static const Kernels table = {OMNI_FAST_KERNELS_PATH, swar_groups, mix, fir};
  return table;
}

}  // namespace omni::fast_kernels::OMNI_FAST_KERNELS_NS
