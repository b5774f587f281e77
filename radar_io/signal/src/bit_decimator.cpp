#include "bit_decimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace omni {
namespace {

constexpr std::uint32_t kM55 = 0x55555555u, kM33 = 0x33333333u, kM0F = 0x0F0F0F0Fu;

// Triangle of byte i-1 (weights k + 1 for sample k, MSB = k 0) and byte i (weights 7 - k),
// per byte lane. With m0 = popcount, m1 = sum k bit_k, A = m0 + m1 and B = 8 m0 - A = 7 m0 - m1:
// y_i = A(byte i-1) + B(byte i), each lane in [0, 64].
inline void weighted_counts(std::uint32_t w, std::uint32_t& a, std::uint32_t& b) {
  const std::uint32_t pairs = w - ((w >> 1) & kM55);  // 2-bit counts of bit pairs
  const std::uint32_t low_pairs = pairs & kM33;       // pairs at k = 2,3 and 6,7
  const std::uint32_t nibbles = low_pairs + ((pairs >> 2) & kM33);
  const std::uint32_t m0 = (nibbles + (nibbles >> 4)) & kM0F;
  const std::uint32_t odd = w & kM55;  // bits at odd k
  const std::uint32_t odd2 = (odd & kM33) + ((odd >> 2) & kM33);
  const std::uint32_t n_odd = (odd2 + (odd2 >> 4)) & kM0F;            // sum over k of (k & 1)
  const std::uint32_t n_two = (low_pairs + (low_pairs >> 4)) & kM0F;  // of (k & 2) / 2
  const std::uint32_t n_four = nibbles & kM0F;                        // of (k & 4) / 4 (low nibble)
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

constexpr long kSwarFactor = 32;
constexpr int kSwarOrder = 2;

// The D = 32, p = 2 stage from the per-byte moments (see the header).
void decimate_swar(std::span<const std::uint32_t> words, long total_samples, long first_group,
                   std::span<std::uint64_t> out, std::vector<std::uint64_t>& scratch) {
  constexpr std::uint64_t zero_volt = 0x0100010001000100ull;  // 256 per lane
  const long n = static_cast<long>(out.size());
  // Groups whose 64 samples [32 g - 32, 32 g + 32) are all data.
  const long lo = std::clamp(1 - first_group, 0L, n);
  const long hi = std::clamp((total_samples - 32) / kSwarFactor + 1 - first_group, lo, n);
  std::fill(out.begin(), out.begin() + lo, zero_volt);
  std::fill(out.begin() + hi, out.end(), zero_volt);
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

long floor_div(long a, long b) {
  return a / b - ((a % b != 0) && ((a < 0) != (b < 0)));
}

// z_g of a J-byte window, per channel from the tables. J is a template parameter so that the
// window's loop unrolls.
template <int J>
void table_outputs(const std::uint32_t* first_word, long step_words, long n, const std::uint16_t* tables,
                   std::uint64_t* out) {
  for (long g = 0; g < n; ++g, first_word += step_words) {
    std::uint32_t s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    for (int j = 0; j < J; ++j) {
      const std::uint16_t* t = tables + 256 * j;
      const std::uint32_t w = first_word[j];
      s0 += t[w & 0xFFu];
      s1 += t[(w >> 8) & 0xFFu];
      s2 += t[(w >> 16) & 0xFFu];
      s3 += t[w >> 24];
    }
    out[g] = static_cast<std::uint64_t>(s0) | (static_cast<std::uint64_t>(s1) << 16) |
             (static_cast<std::uint64_t>(s2) << 32) | (static_cast<std::uint64_t>(s3) << 48);
  }
}

}  // namespace

BitDecimator::BitDecimator(int factor_samples, int order) : factor_(factor_samples), order_(order), weight_(1) {
  if (factor_ == 8 || factor_ == 16 || factor_ == 32)
    for (int i = 0; i < std::clamp(order, 0, 5); ++i) weight_ *= factor_samples;
  if ((factor_ != 8 && factor_ != 16 && factor_ != 32) || order_ < 1 || order_ > 5 || weight_ > 32768)
    throw std::invalid_argument("BitDecimator: no stage of factor " + std::to_string(factor_samples) + " and order " +
                                std::to_string(order));
  const Window w = window(factor_, order_);
  gamma_ = w.gamma;
  if (factor_ == kSwarFactor && order_ == kSwarOrder) return;
  // h = p boxcars of D ones convolved.
  std::vector<long> h(1, 1);
  for (int i = 0; i < order_; ++i) {
    std::vector<long> next(h.size() + static_cast<std::size_t>(factor_ - 1), 0);
    for (std::size_t k = 0; k < h.size(); ++k)
      for (int d = 0; d < factor_; ++d) next[k + static_cast<std::size_t>(d)] += h[k];
    h = std::move(next);
  }
  const int length = w.length, lead_in = w.lead_in;
  window_bytes_ = w.bytes;
  window_lead_ = w.lead;
  tables_.assign(static_cast<std::size_t>(256 * window_bytes_), 0);
  for (int j = 0; j < window_bytes_; ++j)
    for (int v = 0; v < 256; ++v) {
      long sum = 0;
      for (int k = 0; k < 8; ++k) {  // sample k of the byte is bit 7 - k
        const int tap = 8 * j + k - lead_in;
        if (((v >> (7 - k)) & 1) && tap >= 0 && tap < length) sum += h[static_cast<std::size_t>(tap)];
      }
      tables_[static_cast<std::size_t>(256 * j + v)] = static_cast<std::uint16_t>(sum);
    }
}

BitDecimator::Window BitDecimator::window(int factor_samples, int order) {
  Window w;
  if (factor_samples == kSwarFactor && order == kSwarOrder) {
    w.gamma = -1.0;  // the SWAR path's layout
    return w;
  }
  w.length = order * (factor_samples - 1) + 1;
  w.bytes = (w.length + 7) / 8;
  w.lead_in = (8 * w.bytes - w.length) / 2;
  w.lead = w.bytes / 2;
  w.gamma = w.lead_in + 0.5 * (w.length - 1) - 8.0 * static_cast<double>(w.lead);
  return w;
}

double BitDecimator::centre_offset(int factor_samples, int order) {
  return window(factor_samples, order).gamma;
}

std::uint64_t BitDecimator::zero_volt() const {
  return 0x0001000100010001ull * static_cast<std::uint64_t>(weight_ / 4);
}

void BitDecimator::decimate(std::span<const std::uint32_t> words, long total_samples, long first_output,
                            std::span<std::uint64_t> out) {
  if (tables_.empty()) {
    decimate_swar(words, total_samples, first_output, out, scratch_);
    return;
  }
  decimate_by_tables(words.data(), total_samples, first_output, static_cast<long>(out.size()), out.data());
}

void BitDecimator::decimate_by_tables(const std::uint32_t* words, long total_samples, long first_output, long n,
                                      std::uint64_t* out) const {
  const long step = factor_ / 8;  // bytes (words) per output
  // Outputs whose window bytes (D / 8) g - lead .. + J - 1 all hold data.
  const long data_words = total_samples / 8;
  const long g_lo = floor_div(window_lead_ + step - 1, step);
  const long g_hi = floor_div(data_words + window_lead_ - window_bytes_, step) + 1;  // exclusive
  const long lo = std::clamp(g_lo - first_output, 0L, n);
  const long hi = std::clamp(g_hi - first_output, lo, n);
  std::fill(out, out + lo, zero_volt());
  std::fill(out + hi, out + n, zero_volt());
  if (hi <= lo) return;
  const std::uint32_t* first = words + step * (first_output + lo) - window_lead_;
  const std::uint16_t* t = tables_.data();
  switch (window_bytes_) {
    case 1:
      return table_outputs<1>(first, step, hi - lo, t, out + lo);
    case 2:
      return table_outputs<2>(first, step, hi - lo, t, out + lo);
    case 3:
      return table_outputs<3>(first, step, hi - lo, t, out + lo);
    case 4:
      return table_outputs<4>(first, step, hi - lo, t, out + lo);
    case 5:
      return table_outputs<5>(first, step, hi - lo, t, out + lo);
    case 6:
      return table_outputs<6>(first, step, hi - lo, t, out + lo);
    case 7:
      return table_outputs<7>(first, step, hi - lo, t, out + lo);
    case 8:
      return table_outputs<8>(first, step, hi - lo, t, out + lo);
    case 9:
      return table_outputs<9>(first, step, hi - lo, t, out + lo);
    case 10:
      return table_outputs<10>(first, step, hi - lo, t, out + lo);
    case 11:
      return table_outputs<11>(first, step, hi - lo, t, out + lo);
    case 12:
      return table_outputs<12>(first, step, hi - lo, t, out + lo);
    default:
      throw std::logic_error("BitDecimator: window of " + std::to_string(window_bytes_) + " bytes");
  }
}

double BitDecimator::response(int factor_samples, int order, double x) {
  const double s = std::sin(M_PI * x);
  const double b = std::abs(s) < 1e-15 ? 1.0 : std::sin(factor_samples * M_PI * x) / (factor_samples * s);
  return std::pow(b, order);
}

}  // namespace omni
