// The kit's sweep stream as pure functions: FTDI status-byte stripping, sweep framing with
// resynchronisation after corrupt headers and aborted transfers, and RadarEcho packing.

#include <gtest/gtest.h>

#include <numeric>
#include <random>

#include "radar_io/core/sweep_feed.hpp"
#include "radar_io/usb/echo.hpp"
#include "radar_io/usb/protocol.hpp"
#include "radar_io/usb/stream.hpp"

namespace omni::usb {
namespace {

std::vector<std::uint8_t> random_bytes(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::uint8_t> v(n);
  for (auto& b : v) b = static_cast<std::uint8_t>(rng());
  return v;
}

// One sweep frame as the kit sends it: header, B data bytes, 4 L - B filler.
std::vector<std::uint8_t> frame(const std::vector<std::uint8_t>& data, std::uint32_t token = kSweepToken,
                                std::optional<std::uint32_t> words = std::nullopt) {
  const auto l = words.value_or(static_cast<std::uint32_t>((data.size() + 3) / 4));
  std::vector<std::uint8_t> f(8);
  store_le32(token, f.data());
  store_le32(l, f.data() + 4);
  f.insert(f.end(), data.begin(), data.end());
  if (4 * static_cast<std::size_t>(l) > data.size()) f.insert(f.end(), 4 * l - data.size(), 0xEE);
  return f;
}

// Feeds `bytes` in chunks of `chunk` (packet-sized pieces arrive separately).
void feed_in_chunks(SweepAssembler& a, const std::vector<std::uint8_t>& bytes, std::size_t chunk) {
  for (std::size_t at = 0; at < bytes.size(); at += chunk)
    a.feed(std::span(bytes).subspan(at, std::min(chunk, bytes.size() - at)));
}

TEST(UsbStrip, DropsTwoStatusBytesPerPacket) {
  std::vector<std::uint8_t> transfer(512 * 2 + 7);
  std::iota(transfer.begin(), transfer.end(), 0);  // byte value = offset mod 256
  std::vector<std::uint8_t> out;
  EXPECT_EQ(strip_ftdi_status(transfer, out), 0);
  ASSERT_EQ(out.size(), 510u * 2 + 5);
  EXPECT_EQ(out[0], 2);  // packet 0 data starts at offset 2
  EXPECT_EQ(out[509], static_cast<std::uint8_t>(511));
  EXPECT_EQ(out[510], static_cast<std::uint8_t>(514));  // packet 1 starts at 512, data at 514
  EXPECT_EQ(out.back(), static_cast<std::uint8_t>(1030));
}

TEST(UsbStrip, StatusOnlyAndMalformedPackets) {
  std::vector<std::uint8_t> out;
  const std::uint8_t status_only[] = {0x32, 0x60};
  EXPECT_EQ(strip_ftdi_status(status_only, out), 0);
  EXPECT_TRUE(out.empty());
  std::vector<std::uint8_t> one_extra(513, 0x11);
  EXPECT_EQ(strip_ftdi_status(one_extra, out), 1);  // a 1-byte trailing packet has no status
  EXPECT_EQ(out.size(), 510u);
}

TEST(UsbAssembler, FramesSweepsAcrossArbitraryChunks) {
  const std::size_t b = 1250;  // not a multiple of 4: 2 filler bytes per frame
  std::vector<std::uint8_t> stream;
  std::vector<std::vector<std::uint8_t>> data;
  for (int i = 0; i < 3; ++i) {
    data.push_back(random_bytes(b, static_cast<std::uint64_t>(i)));
    const auto f = frame(data.back());
    stream.insert(stream.end(), f.begin(), f.end());
  }
  for (const std::size_t chunk : {std::size_t{1}, std::size_t{7}, std::size_t{510}, stream.size()}) {
    SweepAssembler a(b, 3);
    feed_in_chunks(a, stream, chunk);
    ASSERT_TRUE(a.complete()) << "chunk " << chunk;
    const auto sweeps = a.take();
    ASSERT_EQ(sweeps.size(), 3u);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(sweeps[i].index, i);
      EXPECT_EQ(sweeps[i].data, data[i]);
    }
    EXPECT_EQ(a.stats().corrupt_headers, 0);
    EXPECT_EQ(a.stats().lost_sweeps, 0);
  }
}

TEST(UsbAssembler, ResynchronisesAfterACorruptTokenAndABadLength) {
  const std::size_t b = 1000;
  std::vector<std::uint8_t> stream;
  std::vector<std::vector<std::uint8_t>> data;
  for (int i = 0; i < 5; ++i) {
    data.push_back(random_bytes(b, 100 + static_cast<std::uint64_t>(i)));
    const auto f = i == 1   ? frame(data.back(), 0x000000C0u)             // token corrupt
                   : i == 3 ? frame(data.back(), kSweepToken, b / 4 / 2)  // 4 L < B
                            : frame(data.back());
    stream.insert(stream.end(), f.begin(), f.end());
  }
  SweepAssembler a(b, 5);
  feed_in_chunks(a, stream, 510);
  ASSERT_TRUE(a.complete());
  const auto sweeps = a.take();
  ASSERT_EQ(sweeps.size(), 3u);
  const int expected[] = {0, 2, 4};  // each resync lands on the next sweep, index kept
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(sweeps[k].index, expected[k]);
    EXPECT_EQ(sweeps[k].data, data[expected[k]]);
  }
  EXPECT_EQ(a.stats().corrupt_headers, 2);
  EXPECT_EQ(a.stats().resyncs, 2);
  EXPECT_EQ(a.stats().lost_sweeps, 2);
}

TEST(UsbAssembler, ResynchronisesAfterADroppedByte) {
  const std::size_t b = 800;
  const auto d0 = random_bytes(b, 1), d1 = random_bytes(b, 2), d2 = random_bytes(b, 3);
  auto f0 = frame(d0), f1 = frame(d1), f2 = frame(d2);
  f0.erase(f0.begin() + 100);  // sweep 0 one byte short: its filler eats the next header's start
  std::vector<std::uint8_t> stream = f0;
  stream.insert(stream.end(), f1.begin(), f1.end());
  stream.insert(stream.end(), f2.begin(), f2.end());
  SweepAssembler a(b, 3);
  a.feed(stream);
  ASSERT_TRUE(a.complete());
  const auto sweeps = a.take();
  ASSERT_EQ(sweeps.size(), 2u);  // sweep 0 (damaged but framed) and sweep 2; sweep 1's header was lost
  EXPECT_EQ(sweeps[0].index, 0);
  EXPECT_EQ(sweeps[1].index, 2);
  EXPECT_EQ(sweeps[1].data, d2);
  EXPECT_EQ(a.stats().corrupt_headers, 1);
}

TEST(UsbAssembler, GivesUpWhenTheLastHeaderIsCorrupt) {
  const std::size_t b = 600;
  auto stream = frame(random_bytes(b, 5));
  const auto bad = frame(random_bytes(b, 6), 0x12345678u);
  stream.insert(stream.end(), bad.begin(), bad.end());
  SweepAssembler a(b, 2);
  a.feed(stream);
  EXPECT_TRUE(a.complete());  // no timeout needed: nothing more can follow
  EXPECT_EQ(a.take().size(), 1u);
  EXPECT_EQ(a.stats().lost_sweeps, 1);
}

TEST(UsbAssembler, AbortCountsTheUnfinishedRestAsLost) {
  const std::size_t b = 500;
  auto stream = frame(random_bytes(b, 8));
  const auto cut = frame(random_bytes(b, 9));
  stream.insert(stream.end(), cut.begin(), cut.begin() + 200);  // the transfer stops mid-sweep
  SweepAssembler a(b, 4);
  a.feed(stream);
  EXPECT_FALSE(a.complete());
  a.abort();
  EXPECT_TRUE(a.complete());
  EXPECT_EQ(a.take().size(), 1u);
  EXPECT_EQ(a.stats().lost_sweeps, 3);
  a.feed(std::vector<std::uint8_t>(10, 0));
  EXPECT_EQ(a.trailing_bytes(), 10u);
}

// Sample s of channel c per docs/data-formats.md#packed-echo-layout: word s/8, bit 8c + 7 - s%8.
int contract_bit(const std::vector<std::uint32_t>& words, std::size_t s, int c) {
  return static_cast<int>(words[s / 8] >> (8 * c + 7 - static_cast<int>(s % 8)) & 1u);
}

TEST(UsbEcho, RunsBecomeMessagesWithContractLayoutAndStamps) {
  const std::size_t b = 100;  // 200 samples per channel, whole words
  std::vector<AssembledSweep> sweeps = {{0, random_bytes(b, 20)}, {1, random_bytes(b, 21)}, {3, random_bytes(b, 23)}};
  const EchoRunInfo info{1000.0, 1e-3, 200, "06-FE"};
  const auto echoes = echoes_from_sweeps(sweeps, info);
  ASSERT_EQ(echoes.size(), 2u);
  EXPECT_EQ(echoes[0].n_sweeps, 2);
  EXPECT_DOUBLE_EQ(echoes[0].stamp_s, 1000.0);
  EXPECT_EQ(echoes[1].n_sweeps, 1);
  EXPECT_DOUBLE_EQ(echoes[1].stamp_s, 1000.0 + 3e-3);  // sweep 3 of the acquisition
  EXPECT_EQ(echoes[0].packed_echo.size(), 50u);        // ceil(2 * 200 / 8)
  EXPECT_EQ(echoes[0].ric_config, "06-FE");
  for (std::size_t k = 0; k < 2; ++k)
    for (std::size_t s = 0; s < 200; ++s)
      for (int c = 0; c < 4; ++c) {
        const int fifo_bit = sweeps[k].data[4 * (s / 8) + static_cast<std::size_t>(c)] >> (7 - s % 8) & 1;
        ASSERT_EQ(contract_bit(echoes[0].packed_echo, k * 200 + s, c), fifo_bit) << k << " " << s << " " << c;
      }
}

TEST(UsbEcho, OddSampleCountsArePlacedBitByBit) {
  // N_s = 12: the second sweep starts in the middle of word 1 (docs/data-formats.md: sweep j at sample j N_s).
  std::vector<AssembledSweep> sweeps = {{0, random_bytes(8, 30)}, {1, random_bytes(8, 31)}};
  const auto echoes = echoes_from_sweeps(sweeps, EchoRunInfo{0.0, 1e-3, 12, ""});
  ASSERT_EQ(echoes.size(), 1u);
  ASSERT_EQ(echoes[0].packed_echo.size(), 3u);  // ceil(24 / 8)
  for (std::size_t k = 0; k < 2; ++k)
    for (std::size_t s = 0; s < 12; ++s)
      for (int c = 0; c < 4; ++c) {
        const int fifo_bit = sweeps[k].data[4 * (s / 8) + static_cast<std::size_t>(c)] >> (7 - s % 8) & 1;
        EXPECT_EQ(contract_bit(echoes[0].packed_echo, k * 12 + s, c), fifo_bit);
      }
}

TEST(UsbEcho, RejectsSweepsOutOfOrder) {
  std::vector<AssembledSweep> sweeps = {{2, random_bytes(8, 1)}, {1, random_bytes(8, 2)}};
  EXPECT_THROW(echoes_from_sweeps(sweeps, EchoRunInfo{0.0, 1e-3, 16, ""}), std::invalid_argument);
}

// --record with the kit: every message as received (a rejected one too) reaches the recorder,
// ahead of the decoded sweeps it gives.
TEST(EchoSweepFeed, HandsEveryMessageToTheRecorder) {
  struct ScriptedEchoes : EchoFeed {
    int left = 3;
    std::optional<RadarEcho> next_echo() override {
      if (left == 0) return std::nullopt;
      RadarEcho e;
      e.stamp_s = static_cast<double>(--left);
      return e;
    }
    void request_stop() override { left = 0; }
    std::string describe() const override { return "scripted"; }
  };
  struct Counting : RecordSink {
    std::vector<double> stamps;
    void on_echo(const RadarEcho& echo) override { stamps.push_back(echo.stamp_s); }
    void on_odometry(double, const Iso3&) override {}
    void on_map_odom(double, const Iso3&) override {}
  } sink;
  EchoSweepFeed feed(std::make_unique<ScriptedEchoes>(),
                     [](const RadarEcho& e, std::vector<StampedSweep>& out, std::string& error) {
                       if (e.stamp_s == 1.0) {
                         error = "scripted rejection";
                         return false;
                       }
                       out.push_back({e.stamp_s, 0, {}});
                       return true;
                     });
  ASSERT_TRUE(feed.attach_recorder(&sink));
  std::vector<double> sweeps;
  while (auto s = feed.next()) sweeps.push_back(s->stamp_s);
  EXPECT_EQ(sink.stamps, (std::vector<double>{2.0, 1.0, 0.0}));
  EXPECT_EQ(sweeps, (std::vector<double>{2.0, 0.0}));
  EXPECT_EQ(feed.link_status().counters.at("echoes_rejected"), 1);
}

}  // namespace
}  // namespace omni::usb
