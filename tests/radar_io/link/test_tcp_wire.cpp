// The radar link's wire format: round trips of every packet type, rejection with reasons, and
// resynchronisation of the stream decoder after corrupt bytes.
#include <gtest/gtest.h>

#include <random>

#include "radar_io/link/wire.hpp"
#include "radar_io/link/wire_decoder.hpp"

namespace omni {
namespace {

using wire::StreamDecoder;

RangeProfile test_profile(int n, bool rx3, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  RangeProfile p;
  p.bin_m = 0.0214;
  for (auto* c : {&p.rx1_up, &p.rx2_up, &p.rx1_down, &p.rx2_down})
    for (int k = 0; k < n; ++k) c->push_back({g(rng), g(rng)});
  if (rx3)
    for (auto* c : {&p.rx3_up, &p.rx3_down})
      for (int k = 0; k < n; ++k) c->push_back({g(rng), g(rng)});
  return p;
}

PoseSample test_pose(double t, bool twist) {
  PoseSample p;
  p.stamp_s = t;
  p.frame_id = "odom";
  p.p_frame_base = Vec3(1.5, -0.25, 0.125);
  p.q_frame_base = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  if (twist) p.twist = BaseTwist{Vec3(0.2, 0.0, 0.0), Vec3(0.0, 0.0, 0.1)};
  return p;
}

// Every packet decoded from `bytes` fed in chunks of `chunk` bytes.
std::vector<wire::Packet> decode_all(StreamDecoder& d, const std::vector<std::uint8_t>& bytes, std::size_t chunk) {
  std::vector<wire::Packet> out;
  for (std::size_t i = 0; i < bytes.size(); i += chunk) {
    d.feed({bytes.data() + i, std::min(chunk, bytes.size() - i)});
    while (auto p = d.next()) out.push_back(std::move(*p));
  }
  return out;
}

void append(std::vector<std::uint8_t>& to, const std::vector<std::uint8_t>& bytes) {
  to.insert(to.end(), bytes.begin(), bytes.end());
}

TEST(WireFormat, SweepRoundTripIsExact) {
  for (const bool rx3 : {false, true}) {
    const wire::SweepPacket s{12.375, 1, test_profile(187, rx3, 3)};
    StreamDecoder d;
    const auto packets = decode_all(d, wire::encode(s, 7), 1 << 20);
    ASSERT_EQ(packets.size(), 1u);
    const auto& got = std::get<wire::SweepPacket>(packets[0]);
    EXPECT_EQ(got.stamp_s, s.stamp_s);
    EXPECT_EQ(got.sensor_index, 1);
    EXPECT_EQ(got.profile.bin_m, s.profile.bin_m);
    EXPECT_EQ(got.profile.rx1_up, s.profile.rx1_up);
    EXPECT_EQ(got.profile.rx2_down, s.profile.rx2_down);
    EXPECT_EQ(got.profile.rx3_up, s.profile.rx3_up);
    EXPECT_EQ(got.profile.rx3_down, s.profile.rx3_down);
  }
}

TEST(WireFormat, HeaderLayoutIsLittleEndian) {
  const auto bytes = wire::encode(wire::EndOfStream{}, 0x01020304);
  ASSERT_EQ(bytes.size(), wire::kHeaderBytes);
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 4), "OMNI");
  EXPECT_EQ(bytes[4], 1);  // version 1, low byte first
  EXPECT_EQ(bytes[5], 0);
  EXPECT_EQ(bytes[6], 4);  // type 4 = end
  EXPECT_EQ(bytes[8], 0x04);
  EXPECT_EQ(bytes[11], 0x01);
  EXPECT_EQ(bytes[12], 0);  // payload length 0
}

TEST(WireFormat, EchoAndPoseRoundTrip) {
  RadarEcho e;
  e.stamp_s = 100.5;
  e.ric_config = "06-FE-00-69-60-7A-C0-00-00-00-00-2C-00-00-00-00-01-DC-64";
  e.n_sweeps = 3;
  e.t_sweep_s = 0.005;
  e.packed_echo = {1u, 0xFFFFFFFFu, 0x80000000u, 42u};
  std::vector<std::uint8_t> bytes = wire::encode(e, 1);
  append(bytes, wire::encode(test_pose(100.0, true), 2));
  append(bytes, wire::encode(test_pose(100.1, false), 3));
  StreamDecoder d;
  const auto packets = decode_all(d, bytes, 5);  // byte dribbles across packet boundaries
  ASSERT_EQ(packets.size(), 3u);
  const auto& echo = std::get<RadarEcho>(packets[0]);
  EXPECT_EQ(echo.ric_config, e.ric_config);
  EXPECT_EQ(echo.n_sweeps, 3);
  EXPECT_EQ(echo.t_sweep_s, 0.005);
  EXPECT_EQ(echo.packed_echo, e.packed_echo);
  const auto& pose = std::get<PoseSample>(packets[1]);
  EXPECT_EQ(pose.frame_id, "odom");
  EXPECT_EQ(pose.p_frame_base, test_pose(100.0, true).p_frame_base);
  EXPECT_NEAR(pose.q_frame_base.angularDistance(test_pose(100.0, true).q_frame_base), 0.0, 1e-12);
  ASSERT_TRUE(pose.twist);
  EXPECT_EQ(pose.twist->w_base_rps.z(), 0.1);
  EXPECT_FALSE(std::get<PoseSample>(packets[2]).twist);
  EXPECT_EQ(d.stats().packets, 3);
  EXPECT_EQ(d.stats().rejected, 0);
}

TEST(WireFormat, AnEchoWithoutWordsDecodesToAnEmptyEcho) {
  // fuzz_echo's find (tests/fuzz/echo/corpus/regression_zero_words_memcpy_null): the payload of
  // an echo of 0 words made the reader memcpy into an empty vector's null data() (UB, caught by
  // UBSan); now it decodes to an echo without words, which the echo decoder then rejects.
  RadarEcho e;
  e.stamp_s = 2.0;
  e.n_sweeps = 1;
  e.t_sweep_s = 0.005;
  const std::vector<std::uint8_t> bytes = wire::encode(e, 0);
  const wire::HeaderResult h = wire::parse_header(bytes);
  ASSERT_EQ(h.error, "");
  const wire::PayloadResult r =
      wire::parse_payload(h.header, std::span<const std::uint8_t>(bytes).subspan(wire::kHeaderBytes));
  ASSERT_EQ(r.error, "");
  const auto& echo = std::get<RadarEcho>(r.packet);
  EXPECT_TRUE(echo.packed_echo.empty());
  EXPECT_EQ(echo.ric_config, "");
  EXPECT_EQ(echo.n_sweeps, 1);
}

TEST(WireFormat, EncodeRefusesWhatTheFormatCannotCarry) {
  wire::SweepPacket s{0.0, 0, test_profile(4, false, 1)};
  s.profile.rx2_up.pop_back();
  EXPECT_THROW(wire::encode(s, 0), std::invalid_argument);
  PoseSample p = test_pose(0.0, false);
  p.frame_id = std::string(300, 'x');
  EXPECT_THROW(wire::encode(p, 0), std::invalid_argument);
}

// One good sweep, then the same packet with the given corruption, then another good sweep.
struct Corruption {
  const char* name;
  std::function<void(std::vector<std::uint8_t>&)> apply;
  const char* reason;  // expected start of the reject reason
};

class CorruptPacket : public ::testing::TestWithParam<Corruption> {};

TEST_P(CorruptPacket, IsRejectedWithItsReasonAndTheStreamResynchronises) {
  const auto good = wire::encode(wire::SweepPacket{1.0, 0, test_profile(16, false, 5)}, 0);
  auto bad = wire::encode(wire::SweepPacket{2.0, 0, test_profile(16, false, 6)}, 1);
  GetParam().apply(bad);
  std::vector<std::uint8_t> stream = good;
  append(stream, bad);
  append(stream, wire::encode(wire::SweepPacket{3.0, 0, test_profile(16, false, 7)}, 2));
  StreamDecoder d;
  const auto packets = decode_all(d, stream, 64);
  ASSERT_EQ(packets.size(), 2u) << GetParam().name;
  EXPECT_EQ(std::get<wire::SweepPacket>(packets[0]).stamp_s, 1.0);
  EXPECT_EQ(std::get<wire::SweepPacket>(packets[1]).stamp_s, 3.0);
  EXPECT_EQ(d.stats().rejected, 1);
  ASSERT_EQ(d.stats().reject_reasons.size(), 1u);
  EXPECT_EQ(d.stats().reject_reasons.begin()->first.rfind(GetParam().reason, 0), 0u)
      << d.stats().reject_reasons.begin()->first;
  EXPECT_NE(d.stats().last_reject.find("byte offset " + std::to_string(good.size())), std::string::npos)
      << d.stats().last_reject;
  EXPECT_EQ(d.stats().sequence_gaps, 1);
}

// Rewrites the header CRC after changing header bytes, so that the field check is reached.
void fix_header_crc(std::vector<std::uint8_t>& b) {
  const std::uint32_t crc = wire::crc32_of({b.data(), 20});
  for (int i = 0; i < 4; ++i) b[20 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
}

INSTANTIATE_TEST_SUITE_P(
    Wire, CorruptPacket,
    ::testing::Values(
        Corruption{"payload_bit", [](auto& b) { b[40] ^= 0x10; }, "sweep: payload CRC mismatch"},
        Corruption{"header_bit", [](auto& b) { b[13] ^= 0x01; }, "header: CRC mismatch"},
        Corruption{"version",
                   [](auto& b) {
                     b[4] = 9;
                     fix_header_crc(b);
                   },
                   "header: unsupported version 9"},
        Corruption{"type",
                   [](auto& b) {
                     b[6] = 77;
                     fix_header_crc(b);
                   },
                   "header: unknown packet type 77"},
        Corruption{"huge_length",
                   [](auto& b) {
                     b[15] = 0x7F;
                     fix_header_crc(b);
                   },
                   "header: payload of"},
        Corruption{"truncated", [](auto& b) { b.resize(b.size() - 9); }, "sweep: payload CRC mismatch"},
        Corruption{
            "channels",
            [](auto& b) {
              b[wire::kHeaderBytes + 18] = 5;  // n_channels = 5, CRCs made consistent
              const std::uint32_t crc = wire::crc32_of({b.data() + wire::kHeaderBytes, b.size() - wire::kHeaderBytes});
              for (int i = 0; i < 4; ++i)
                b[16 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
              fix_header_crc(b);
            },
            "sweep: 5 channels"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(WireFormat, GarbageBetweenPacketsIsSkippedAndCounted) {
  std::mt19937 rng(11);
  std::vector<std::uint8_t> stream;
  std::vector<std::uint8_t> junk(1000);
  for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
  junk[100] = 'O', junk[101] = 'M', junk[102] = 'N', junk[103] = 'I';  // a false magic word
  append(stream, junk);
  for (std::uint32_t i = 0; i < 5; ++i) {
    append(stream, wire::encode(test_pose(i, false), i));
    append(stream, junk);
  }
  StreamDecoder d;
  const auto packets = decode_all(d, stream, 333);
  EXPECT_EQ(packets.size(), 5u);
  EXPECT_GE(d.stats().skipped_bytes, 6 * 1000 - 6 * 4);
  EXPECT_GE(d.stats().rejected, 6);  // at least the planted false magic words
}

TEST(WireFormat, PosePayloadValuesAreChecked) {
  PoseSample p = test_pose(1.0, false);
  p.q_frame_base.coeffs() *= 1.2;  // not a unit quaternion: the encoder sends it as it is
  StreamDecoder d;
  EXPECT_TRUE(decode_all(d, wire::encode(p, 0), 1000).empty());
  EXPECT_EQ(d.stats().reject_reasons.begin()->first,
            "pose: quaternion is not a unit quaternion (|q|^2 off by more than 0.01)");
}

}  // namespace
}  // namespace omni
