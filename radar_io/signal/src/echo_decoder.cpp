#include "radar_io/signal/echo_decoder.hpp"

#include <cmath>
#include <stdexcept>

namespace omni {
namespace {

// Volts of the 8 samples a byte holds, earliest (most significant bit) first.
struct ByteVolts {
  std::array<std::array<float, 8>, 256> v{};
  ByteVolts() {
    for (int b = 0; b < 256; ++b)
      for (int k = 0; k < 8; ++k)
        v[static_cast<std::size_t>(b)][static_cast<std::size_t>(k)] =
            static_cast<float>(kBitLow_v + kBitStep_v * ((b >> (7 - k)) & 1));
  }
};
const ByteVolts& byte_volts() {
  static const ByteVolts table;
  return table;
}

std::string fmt_ms(double t_s) {
  return std::to_string(t_s * 1e3) + " ms";
}

}  // namespace

const char* echo_reject_name(EchoReject reason) {
  switch (reason) {
    case EchoReject::SweepCount:
      return "sweep_count";
    case EchoReject::SweepTime:
      return "sweep_time";
    case EchoReject::TooFewWords:
      return "too_few_words";
    case EchoReject::BadStamp:
      return "bad_stamp";
  }
  return "?";
}

long EchoCounts::rejected_total() const {
  long n = 0;
  for (long r : rejected) n += r;
  return n;
}

EchoCheck check_echo(const RadarEcho& echo, double sample_rate_hz) {
  EchoCheck check;
  auto reject = [&](EchoReject reason, std::string detail) {
    check.reason = reason;
    check.detail = std::move(detail);
    return check;
  };
  if (echo.n_sweeps < 1 || echo.n_sweeps > kMaxSweepsPerEcho)
    return reject(EchoReject::SweepCount, "n_sweeps " + std::to_string(echo.n_sweeps) + " outside 1-50");
  // A relative slack of 1e-9 lets 0.0005 and 0.05 written as floats pass.
  if (!std::isfinite(echo.t_sweep_s) || echo.t_sweep_s < kMinSweep_s * (1.0 - 1e-9) ||
      echo.t_sweep_s > kMaxSweep_s * (1.0 + 1e-9))
    return reject(EchoReject::SweepTime, "t_sweep " + fmt_ms(echo.t_sweep_s) + " outside 0.5-50 ms");
  if (!std::isfinite(echo.stamp_s)) return reject(EchoReject::BadStamp, "stamp is not finite");
  EchoLayout layout;
  layout.stamp_s = echo.stamp_s;
  layout.t_sweep_s = echo.t_sweep_s;
  layout.n_sweeps = echo.n_sweeps;
  layout.samples_per_sweep = std::lround(sample_rate_hz * echo.t_sweep_s);
  layout.samples_per_half = layout.samples_per_sweep / 2;
  layout.words_needed = static_cast<std::size_t>((layout.total_samples() + 7) / 8);
  if (echo.packed_echo.size() < layout.words_needed)
    return reject(EchoReject::TooFewWords, "packed_echo has " + std::to_string(echo.packed_echo.size()) + " words, " +
                                               std::to_string(echo.n_sweeps) + " sweeps of " + fmt_ms(echo.t_sweep_s) +
                                               " need " + std::to_string(layout.words_needed));
  check.layout = layout;
  return check;
}

std::optional<EchoLayout> EchoDecoder::accept(const RadarEcho& echo) {
  EchoCheck check = check_echo(echo, sample_rate_hz_);
  if (check.layout) {
    ++counts_.accepted;
    return check.layout;
  }
  ++counts_.rejected[static_cast<std::size_t>(check.reason)];
  last_rejection_ = std::string(echo_reject_name(check.reason)) + ": " + check.detail;
  return std::nullopt;
}

void decode_sweep(const RadarEcho& echo, const EchoLayout& layout, int sweep, SweepSamples& out) {
  if (sweep < 0 || sweep >= layout.n_sweeps)
    throw std::out_of_range("decode_sweep: sweep " + std::to_string(sweep) + " of " + std::to_string(layout.n_sweeps));
  const long n = 2 * layout.samples_per_half;
  const long first = layout.sweep_start(sweep);
  out.samples_per_half = layout.samples_per_half;
  out.rx1.resize(static_cast<std::size_t>(n));
  out.rx2.resize(static_cast<std::size_t>(n));
  const auto& lut = byte_volts().v;
  const std::uint32_t* words = echo.packed_echo.data();
  cfloat* rx1 = out.rx1.data();
  cfloat* rx2 = out.rx2.data();
  for (long w = first / 8; w * 8 < first + n; ++w) {
    const std::uint32_t word = words[w];
    const auto& i1 = lut[word & 0xFFu];
    const auto& q1 = lut[(word >> 8) & 0xFFu];
    const auto& i2 = lut[(word >> 16) & 0xFFu];
    const auto& q2 = lut[word >> 24];
    const long base = w * 8 - first;  // index in the sweep of this word's first sample
    const long k0 = base < 0 ? -base : 0;
    const long k1 = base + 8 > n ? n - base : 8;
    for (long k = k0; k < k1; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      rx1[base + k] = cfloat(i1[kk], q1[kk]);
      rx2[base + k] = cfloat(i2[kk], q2[kk]);
    }
  }
}

}  // namespace omni
