#pragma once
// Packed RadarEcho words -> complex baseband per receiver (docs/data-formats.md#packed-echo-layout).
//
// Word i, byte c (bits 8c .. 8c+7) is channel c: 0 Rx1 I, 1 Rx1 Q, 2 Rx2 I, 3 Rx2 Q. Sample
// 8i + k of a channel is bit 8c + 7 - k (most significant bit = earliest sample); volts are
// 4.8 * bit - 1.2. A message holds n_sweeps sweeps of N_s = round(fs t_sweep) samples back to
// back; sweep j starts at sample j N_s, its first N_r = floor(N_s / 2) samples rise and the
// next N_r fall. Words past ceil(n_sweeps N_s / 8) are padding and never read.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "radar_io/core/radar_echo.hpp"
#include "radar_io/core/types.hpp"

namespace omni {

inline constexpr double kBitLow_v = -1.2;  // volts of a 0 bit
inline constexpr double kBitStep_v = 4.8;  // a 1 bit is kBitLow_v + kBitStep_v = 3.6 V
inline constexpr double kMinSweep_s = 0.5e-3, kMaxSweep_s = 50.0e-3;
inline constexpr int kMaxSweepsPerEcho = 50;

// Why a message was not decoded.
enum class EchoReject { SweepCount, SweepTime, TooFewWords, BadStamp };
inline constexpr std::size_t kEchoRejectKinds = 4;
const char* echo_reject_name(EchoReject reason);

// Where the samples of one accepted message lie.
struct EchoLayout {
  double stamp_s = 0.0;
  double t_sweep_s = 0.0;
  int n_sweeps = 0;
  long samples_per_sweep = 0;    // N_s
  long samples_per_half = 0;     // N_r
  std::size_t words_needed = 0;  // ceil(n_sweeps N_s / 8)

  long sweep_start(int j) const { return j * samples_per_sweep; }
  long half_start(int j, bool falling) const { return sweep_start(j) + (falling ? samples_per_half : 0); }
  long total_samples() const { return n_sweeps * samples_per_sweep; }
  double sweep_stamp_s(int j) const { return stamp_s + j * t_sweep_s; }
};

// The verdict on one message: a layout when it is decodable, else the reason and a message
// naming the offending field (and word count).
struct EchoCheck {
  std::optional<EchoLayout> layout;
  EchoReject reason = EchoReject::SweepCount;
  std::string detail;
};

// Checks n_sweeps in 1..50, t_sweep in [0.5, 50] ms, a finite stamp and enough words for
// sample_rate_hz. Never throws for bad message content.
EchoCheck check_echo(const RadarEcho& echo, double sample_rate_hz);

struct EchoCounts {
  long accepted = 0;
  std::array<long, kEchoRejectKinds> rejected{};  // indexed by EchoReject
  long rejected_total() const;
};

// check_echo with a tally, for sources that skip bad messages and report how many.
class EchoDecoder {
 public:
  explicit EchoDecoder(double sample_rate_hz) : sample_rate_hz_(sample_rate_hz) {}
  // The layout of an acceptable message; nullopt (counted, last_rejection() says why) otherwise.
  std::optional<EchoLayout> accept(const RadarEcho& echo);
  const EchoCounts& counts() const { return counts_; }
  const std::string& last_rejection() const { return last_rejection_; }
  double sample_rate_hz() const { return sample_rate_hz_; }

 private:
  double sample_rate_hz_;
  EchoCounts counts_;
  std::string last_rejection_;
};

// Complex baseband of one sweep in volts, S = I + jQ per receiver: 2 N_r samples each, the
// rising half first.
struct SweepSamples {
  long samples_per_half = 0;
  std::vector<cfloat> rx1, rx2;

  std::span<const cfloat> half(const std::vector<cfloat>& rx, bool falling) const {
    return std::span<const cfloat>(rx).subspan(falling ? static_cast<std::size_t>(samples_per_half) : 0,
                                               static_cast<std::size_t>(samples_per_half));
  }
};

// Unpacks sweep `sweep` (0 <= sweep < layout.n_sweeps) of a message check_echo accepted into
// `out`, reusing its storage. Throws std::out_of_range for a sweep index outside the layout.
void decode_sweep(const RadarEcho& echo, const EchoLayout& layout, int sweep, SweepSamples& out);

// Bit of `channel` (0..3) at sample `sample` of the packed words (sample < 8 words.size()).
inline int echo_bit(std::span<const std::uint32_t> words, int channel, long sample) {
  const std::uint32_t w = words[static_cast<std::size_t>(sample / 8)];
  return static_cast<int>((w >> (8 * channel + 7 - static_cast<int>(sample % 8))) & 1u);
}

}  // namespace omni
