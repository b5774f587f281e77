#include "bit_decimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace omni {
namespace {

constexpr long kSwarFactor = 32;
constexpr int kSwarOrder = 2;

// The D = 32, p = 2 stage from the per-byte moments (see the header).
void decimate_swar(std::span<const std::uint32_t> words, long total_samples, long first_group,
                   std::span<std::uint64_t> out, const fast_kernels::Kernels& kernels) {
  constexpr std::uint64_t zero_volt = 0x0100010001000100ull;  // 256 per lane
  const long n = static_cast<long>(out.size());
  // Groups whose 64 samples [32 g - 32, 32 g + 32) are all data.
  const long lo = std::clamp(1 - first_group, 0L, n);
  const long hi = std::clamp((total_samples - 32) / kSwarFactor + 1 - first_group, lo, n);
  std::fill(out.begin(), out.begin() + lo, zero_volt);
  std::fill(out.begin() + hi, out.end(), zero_volt);
  if (hi <= lo) return;
  // Group g reads words 4 g - 4 .. 4 g + 3 (y_i = A(word i - 1) + B(word i), see the header).
  kernels.swar_groups(words.data() + 4 * (first_group + lo) - 4, hi - lo, out.data() + lo);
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

BitDecimator::BitDecimator(int factor_samples, int order, const fast_kernels::Kernels& kernels)
    : kernels_(&kernels), factor_(factor_samples), order_(order), weight_(1) {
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
    decimate_swar(words, total_samples, first_output, out, *kernels_);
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
