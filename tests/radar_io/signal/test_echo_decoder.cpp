// The packed RadarEcho layout (docs/data-formats.md#packed-echo-layout) against hand-computed words, and
// the rejection of messages that break it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "radar_io/signal/echo_decoder.hpp"

namespace omni {
namespace {

// 20 kHz and 1 ms: N_s = 20 samples per sweep, N_r = 10, and a sweep needs 2.5 words.
constexpr double kFs = 20000.0;
constexpr double kSweep_s = 1e-3;

RadarEcho echo_of(std::vector<std::uint32_t> words, int n_sweeps = 1) {
  RadarEcho e;
  e.stamp_s = 12.5;
  e.n_sweeps = static_cast<std::uint8_t>(n_sweeps);
  e.t_sweep_s = kSweep_s;
  e.packed_echo = std::move(words);
  return e;
}

// Independent packer straight from the sentence in docs/data-formats.md: sample 8i + k of channel c is bit
// 8c + 7 - k of word i.
std::vector<std::uint32_t> pack(const std::vector<std::array<int, 4>>& samples) {
  std::vector<std::uint32_t> words((samples.size() + 7) / 8, 0u);
  for (std::size_t n = 0; n < samples.size(); ++n)
    for (int c = 0; c < 4; ++c)
      if (samples[n][static_cast<std::size_t>(c)]) words[n / 8] |= 1u << (8 * c + 7 - static_cast<int>(n % 8));
  return words;
}

float volts(int bit) {
  return bit ? 3.6f : -1.2f;
}

TEST(EchoDecoder, HandComputedWordEveryChannelMsbFirst) {
  // Byte 0 (Rx1 I) 0x81: samples 0 and 7; byte 1 (Rx1 Q) 0x40: sample 1; byte 2 (Rx2 I) 0x0F:
  // samples 4-7; byte 3 (Rx2 Q) 0xF0: samples 0-3.
  const RadarEcho e = echo_of({0xF00F4081u, 0u, 0u});
  const EchoCheck check = check_echo(e, kFs);
  ASSERT_TRUE(check.layout) << check.detail;
  SweepSamples s;
  decode_sweep(e, *check.layout, 0, s);
  ASSERT_EQ(s.rx1.size(), 20u);
  const int i1[8] = {1, 0, 0, 0, 0, 0, 0, 1}, q1[8] = {0, 1, 0, 0, 0, 0, 0, 0};
  const int i2[8] = {0, 0, 0, 0, 1, 1, 1, 1}, q2[8] = {1, 1, 1, 1, 0, 0, 0, 0};
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(s.rx1[static_cast<std::size_t>(k)], cfloat(volts(i1[k]), volts(q1[k]))) << k;
    EXPECT_EQ(s.rx2[static_cast<std::size_t>(k)], cfloat(volts(i2[k]), volts(q2[k]))) << k;
  }
  for (std::size_t k = 8; k < 20; ++k) EXPECT_EQ(s.rx1[k], cfloat(-1.2f, -1.2f)) << k;
  EXPECT_EQ(echo_bit(e.packed_echo, 0, 7), 1);
  EXPECT_EQ(echo_bit(e.packed_echo, 3, 3), 1);
  EXPECT_EQ(echo_bit(e.packed_echo, 3, 4), 0);
}

TEST(EchoDecoder, SweepsAndHalvesWithAPartlyFilledLastWord) {
  // Three sweeps of 20 samples: 60 samples, 7.5 words -> 8 words, the last half filled.
  // Sweep 1 starts in the middle of word 2.
  std::mt19937 rng(7);
  std::vector<std::array<int, 4>> samples(60);
  for (auto& s : samples)
    for (int& b : s) b = static_cast<int>(rng() & 1u);
  std::vector<std::uint32_t> words = pack(samples);
  ASSERT_EQ(words.size(), 8u);
  words.back() |= 0x0F0F0F0Fu;  // bits of samples 60-63, which do not exist: never read
  const RadarEcho e = echo_of(words, 3);
  const EchoCheck check = check_echo(e, kFs);
  ASSERT_TRUE(check.layout);
  EXPECT_EQ(check.layout->samples_per_sweep, 20);
  EXPECT_EQ(check.layout->samples_per_half, 10);
  EXPECT_EQ(check.layout->words_needed, 8u);
  SweepSamples s;
  for (int j = 0; j < 3; ++j) {
    decode_sweep(e, *check.layout, j, s);
    EXPECT_DOUBLE_EQ(check.layout->sweep_stamp_s(j), 12.5 + j * kSweep_s);
    for (int half = 0; half < 2; ++half) {
      const auto h1 = s.half(s.rx1, half == 1), h2 = s.half(s.rx2, half == 1);
      ASSERT_EQ(h1.size(), 10u);
      for (std::size_t k = 0; k < 10; ++k) {
        const auto& t = samples[static_cast<std::size_t>(20 * j + 10 * half) + k];
        EXPECT_EQ(h1[k], cfloat(volts(t[0]), volts(t[1])));
        EXPECT_EQ(h2[k], cfloat(volts(t[2]), volts(t[3])));
      }
    }
  }
}

TEST(EchoDecoder, OddSweepLengthLeavesTheLastSampleOut) {
  // 21 samples per sweep: N_r = 10, sample 20 of each sweep belongs to neither half.
  std::vector<std::array<int, 4>> samples(42, {0, 0, 0, 0});
  samples[20] = {1, 1, 1, 1};
  samples[21] = {1, 0, 1, 0};  // first sample of sweep 1
  RadarEcho e = echo_of(pack(samples), 2);
  e.t_sweep_s = 21.0 / kFs;
  const EchoCheck check = check_echo(e, kFs);
  ASSERT_TRUE(check.layout);
  EXPECT_EQ(check.layout->samples_per_half, 10);
  SweepSamples s;
  decode_sweep(e, *check.layout, 0, s);
  for (const cfloat& v : s.rx1) EXPECT_EQ(v, cfloat(-1.2f, -1.2f));
  decode_sweep(e, *check.layout, 1, s);
  EXPECT_EQ(s.rx1[0], cfloat(3.6f, -1.2f));
  EXPECT_EQ(s.rx2[0], cfloat(3.6f, -1.2f));
}

TEST(EchoDecoder, PaddingWordsAreIgnored) {
  std::vector<std::uint32_t> words = {0x12345678u, 0x9ABCDEF0u, 0x0F0F0F0Fu};
  SweepSamples plain, padded;
  const RadarEcho a = echo_of(words);
  decode_sweep(a, *check_echo(a, kFs).layout, 0, plain);
  words.insert(words.end(), {0u, 0u, 0xFFFFFFFFu});
  const RadarEcho b = echo_of(words);
  const EchoCheck check = check_echo(b, kFs);
  ASSERT_TRUE(check.layout);
  EXPECT_EQ(check.layout->words_needed, 3u);
  decode_sweep(b, *check.layout, 0, padded);
  EXPECT_EQ(plain.rx1, padded.rx1);
  EXPECT_EQ(plain.rx2, padded.rx2);
}

TEST(EchoDecoder, BrokenMessagesAreRejectedWithAReasonAndCounted) {
  EchoDecoder decoder(kFs);
  const auto expect_reject = [&](RadarEcho e, EchoReject reason, const std::string& word) {
    EXPECT_FALSE(decoder.accept(e));
    const EchoCheck check = check_echo(e, kFs);
    EXPECT_FALSE(check.layout);
    EXPECT_EQ(check.reason, reason);
    EXPECT_NE(check.detail.find(word), std::string::npos) << check.detail;
  };
  RadarEcho e = echo_of({0u, 0u, 0u});
  e.n_sweeps = 0;
  expect_reject(e, EchoReject::SweepCount, "n_sweeps");
  e.n_sweeps = 51;
  expect_reject(e, EchoReject::SweepCount, "n_sweeps");
  e = echo_of({0u, 0u, 0u});
  e.t_sweep_s = 0.4e-3;
  expect_reject(e, EchoReject::SweepTime, "t_sweep");
  e.t_sweep_s = 51e-3;
  expect_reject(e, EchoReject::SweepTime, "t_sweep");
  e.t_sweep_s = std::numeric_limits<double>::quiet_NaN();
  expect_reject(e, EchoReject::SweepTime, "t_sweep");
  e = echo_of({0u, 0u});  // 20 samples need 3 words
  expect_reject(e, EchoReject::TooFewWords, "need 3");
  e = echo_of({});
  expect_reject(e, EchoReject::TooFewWords, "0 words");
  e = echo_of({0u, 0u, 0u});
  e.stamp_s = std::numeric_limits<double>::infinity();
  expect_reject(e, EchoReject::BadStamp, "stamp");
  EXPECT_TRUE(decoder.accept(echo_of({0u, 0u, 0u})));
  EXPECT_EQ(decoder.counts().accepted, 1);
  EXPECT_EQ(decoder.counts().rejected_total(), 8);
  EXPECT_EQ(decoder.counts().rejected[static_cast<std::size_t>(EchoReject::SweepTime)], 3);
  EXPECT_EQ(decoder.counts().rejected[static_cast<std::size_t>(EchoReject::TooFewWords)], 2);
  EXPECT_NE(decoder.last_rejection().find("bad_stamp"), std::string::npos);
}

TEST(EchoDecoder, LimitsOfTheContractAreAccepted) {
  RadarEcho e = echo_of(std::vector<std::uint32_t>(50 * 3, 0u), 50);
  EXPECT_TRUE(check_echo(e, kFs).layout);
  e = echo_of(std::vector<std::uint32_t>(2, 0u));
  e.t_sweep_s = 0.0005;  // 10 samples: 2 words
  EXPECT_TRUE(check_echo(e, kFs).layout);
  e = echo_of(std::vector<std::uint32_t>(125, 0u));
  e.t_sweep_s = 0.05;  // 1000 samples
  EXPECT_TRUE(check_echo(e, kFs).layout);
}

TEST(EchoDecoder, SweepOutsideTheLayoutThrows) {
  const RadarEcho e = echo_of({0u, 0u, 0u});
  SweepSamples s;
  EXPECT_THROW(decode_sweep(e, *check_echo(e, kFs).layout, 1, s), std::out_of_range);
}

}  // namespace
}  // namespace omni
