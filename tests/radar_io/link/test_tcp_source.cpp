// The tcp: source against a scripted link (poses and sweeps, corrupt bytes, a dropped
// connection, the end of the stream) and against the streamer radar_emulator uses.
#include <gtest/gtest.h>

#include <thread>

#include <filesystem>

#include "radar_io/bag/reader.hpp"
#include "radar_io/bag/writer.hpp"
#include "radar_io/link/socket.hpp"
#include "radar_io/link/streamer.hpp"
#include "radar_io/link/tcp_source.hpp"
#include "radar_io/link/wire.hpp"
#include "sim/scene.hpp"
#include "sim/source.hpp"

namespace omni {
namespace {

const std::string kRoot = OMNI_SOURCE_DIR;

RangeProfile small_profile(float v) {
  RangeProfile p;
  p.bin_m = 0.02;
  for (auto* c : {&p.rx1_up, &p.rx2_up, &p.rx1_down, &p.rx2_down}) c->assign(8, {v, -v});
  return p;
}

void send(const net::Socket& s, const std::vector<std::uint8_t>& bytes) {
  std::string error;
  ASSERT_TRUE(net::send_all(s, bytes, 2.0, error)) << error;
}

TEST(TcpSource, PairsSweepsWithPosesAcrossCorruptionAndAReconnect) {
  net::Socket listener = net::listen_tcp(net::parse_endpoint("127.0.0.1:0"));
  const std::uint16_t port = net::local_port(listener);
  std::thread link([&] {
    std::uint32_t seq = 0;
    auto pose = [&](double t, double x) {
      PoseSample p;
      p.stamp_s = t;
      p.p_frame_base = Vec3(x, 0, 0);
      return wire::encode(p, seq++);
    };
    auto sweep = [&](double t) {
      return wire::encode(wire::SweepPacket{t, 0, small_profile(static_cast<float>(t))}, seq++);
    };
    {
      net::Socket c = net::accept_tcp(listener, 5.0);
      ASSERT_TRUE(c.valid());
      send(c, sweep(0.5));  // before any pose: dropped
      send(c, pose(1.0, 0.0));
      send(c, sweep(1.05));  // waits for the next pose
      send(c, pose(1.1, 1.0));
      std::vector<std::uint8_t> junk(100, 0xAB);
      send(c, junk);
      auto bad = sweep(1.07);
      bad[30] ^= 0xFF;
      send(c, bad);
      auto partial = sweep(1.08);
      partial.resize(partial.size() / 2);
      send(c, partial);  // the connection goes mid-packet
    }
    net::Socket c = net::accept_tcp(listener, 5.0);
    ASSERT_TRUE(c.valid());
    send(c, sweep(1.15));  // waits for the pose on the new connection
    send(c, pose(1.2, 2.0));
    send(c, wire::encode(wire::EndOfStream{}, seq++));
  });
  TcpSourceOptions o;
  o.reconnect_min_s = 0.02;
  TcpSource source(net::parse_endpoint("127.0.0.1:" + std::to_string(port)), o);
  std::vector<Frame> frames;
  while (auto f = source.next()) frames.push_back(std::move(*f));
  link.join();
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].stamp_s, 1.05);
  EXPECT_NEAR(frames[0].T_world_base.translation().x(), 0.5, 1e-12);
  EXPECT_EQ(frames[0].profile.rx1_up[3], cfloat(1.05f, -1.05f));
  EXPECT_EQ(frames[1].stamp_s, 1.15);
  EXPECT_NEAR(frames[1].T_world_base.translation().x(), 1.5, 1e-12);
  const LinkStatus s = source.link_status();
  EXPECT_EQ(s.rejected, 1);
  EXPECT_EQ(s.counters.at("reject: sweep: payload CRC mismatch"), 1);
  // The junk, then the corrupt packet after its first byte (scanned for the next magic word).
  const long sweep_bytes = static_cast<long>(wire::kHeaderBytes) + 24 + 4 * 8 * 8;
  EXPECT_EQ(s.counters.at("skipped_bytes"), 100 + sweep_bytes - 1);
  EXPECT_EQ(s.counters.at("sweeps_before_first_pose"), 1);
  EXPECT_EQ(s.disconnects, 1);
  EXPECT_EQ(s.reconnects, 1);
  EXPECT_FALSE(s.connected);
}

// A peer that goes without closing (power lost, cable pulled: the connection stays half-open and
// no FIN or RST ever comes) is noticed by its silence and the link is connected again.
TEST(TcpSource, AHalfOpenPeerIsDetectedBySilenceAndReconnected) {
  net::Socket listener = net::listen_tcp(net::parse_endpoint("127.0.0.1:0"));
  const std::uint16_t port = net::local_port(listener);
  std::thread link([&] {
    std::uint32_t seq = 0;
    auto pose = [&](double t) {
      PoseSample p;
      p.stamp_s = t;
      return wire::encode(p, seq++);
    };
    auto sweep = [&](double t) { return wire::encode(wire::SweepPacket{t, 0, small_profile(1.0f)}, seq++); };
    net::Socket first = net::accept_tcp(listener, 60.0);
    ASSERT_TRUE(first.valid());
    send(first, pose(1.0));
    send(first, sweep(1.05));
    send(first, pose(1.1));
    // Silent from here on, and never closed while the source reconnects.
    net::Socket second = net::accept_tcp(listener, 60.0);
    ASSERT_TRUE(second.valid()) << "the source did not reconnect to a silent peer";
    send(second, sweep(1.15));
    send(second, pose(1.2));
    send(second, wire::encode(wire::EndOfStream{}, seq++));
  });
  TcpSourceOptions o;
  o.reconnect_min_s = 0.02;
  o.idle_timeout_s = 0.3;
  TcpSource source(net::parse_endpoint("127.0.0.1:" + std::to_string(port)), o);
  std::vector<double> stamps;
  while (auto f = source.next()) stamps.push_back(f->stamp_s);
  link.join();
  EXPECT_EQ(stamps, (std::vector<double>{1.05, 1.15}));
  const LinkStatus s = source.link_status();
  EXPECT_EQ(s.disconnects, 1);
  EXPECT_EQ(s.reconnects, 1);
  EXPECT_NE(s.last_error.find("no data for"), std::string::npos) << s.last_error;
}

TEST(TcpSource, InterruptReturnsWhileNoServerIsThere) {
  const net::Socket listener = net::listen_tcp(net::parse_endpoint("127.0.0.1:0"));
  const std::uint16_t port = net::local_port(listener);  // listening, never accepting or sending
  TcpSource source(net::parse_endpoint("127.0.0.1:" + std::to_string(port)), {});
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    source.interrupt();
  });
  EXPECT_FALSE(source.next());
  stopper.join();
}

TEST(TcpSource, ReceivesExactlyWhatTheStreamerSendsOfASimulatedScene) {
  const Scene scene = load_scene(kRoot + "/config/scenes/side_cans.yaml");
  RadarMount mount;
  mount.yaw_deg = 90.0;
  SimOptions sim;
  SimSource reference(scene, RadarParams{}, mount, sim);
  SimSource streamed(scene, RadarParams{}, mount, sim);
  net::Socket listener = net::listen_tcp(net::parse_endpoint("127.0.0.1:0"));
  const std::uint16_t port = net::local_port(listener);
  StreamerOptions so;
  so.speed = 0.0;
  TcpStreamer streamer(std::move(listener), streamed, so);
  std::thread sender([&] { streamer.run(nullptr); });
  TcpSource source(net::parse_endpoint("127.0.0.1:" + std::to_string(port)), {});
  long n = 0;
  while (auto f = source.next()) {
    const std::optional<Frame> r = reference.next();
    ASSERT_TRUE(r);
    EXPECT_EQ(f->stamp_s, r->stamp_s);
    EXPECT_TRUE(f->T_world_base.isApprox(r->T_world_base, 1e-12));
    EXPECT_EQ(f->profile.rx2_down, r->profile.rx2_down);
    ++n;
  }
  sender.join();
  EXPECT_FALSE(reference.next());
  EXPECT_EQ(n, streamer.stats().frames);
  EXPECT_EQ(source.link_status().sweeps_without_pose, 0);
  EXPECT_EQ(source.link_status().rejected, 0);
}

// --record on a tcp: link: echo packets and poses go into the bag as received; range-profile
// sweep packets cannot and are counted.
TEST(TcpSource, RecordsEchoPacketsAndPosesIntoABag) {
  net::Socket listener = net::listen_tcp(net::parse_endpoint("127.0.0.1:0"));
  const std::uint16_t port = net::local_port(listener);
  RadarEcho echo;
  echo.stamp_s = 1.05;
  echo.ric_config = "06-FE-00-69-00-00-00-00-00-00-00-00-00-00-00-00-00-00-00";
  echo.packed_echo.assign(64, 0xA5A5A5A5u);
  std::thread link([&] {
    std::uint32_t seq = 0;
    net::Socket c = net::accept_tcp(listener, 5.0);
    ASSERT_TRUE(c.valid());
    PoseSample p;
    p.stamp_s = 1.0;
    send(c, wire::encode(p, seq++));
    send(c, wire::encode(echo, seq++));
    send(c, wire::encode(wire::SweepPacket{1.07, 0, small_profile(1.0f)}, seq++));
    p.stamp_s = 1.1;
    p.p_frame_base = Vec3(0.5, 0.0, 0.0);
    send(c, wire::encode(p, seq++));
    send(c, wire::encode(wire::EndOfStream{}, seq++));
  });
  const std::string bag = ::testing::TempDir() + "/tcp_record.bag";
  {
    BagWriter writer(bag, BagOptions{});
    TcpSource source(net::parse_endpoint("127.0.0.1:" + std::to_string(port)), TcpSourceOptions{});
    ASSERT_TRUE(source.attach_recorder(&writer));
    while (source.next()) {
    }
    link.join();
    EXPECT_EQ(source.link_status().counters.at("sweeps_not_recorded"), 1);
    writer.close();
    EXPECT_EQ(writer.messages(), 3);
  }
  BagReader reader(bag, BagOptions{});
  std::vector<BagMessage> messages;
  for (BagMessage m; reader.next(m);) messages.push_back(m);
  ASSERT_EQ(messages.size(), 3u);
  long radar = 0, odometry = 0;
  for (const BagMessage& m : messages) {
    if (m.kind == BagTopicKind::Radar) {
      ++radar;
      EXPECT_EQ(m.echo.packed_echo, echo.packed_echo);
      EXPECT_EQ(m.echo.ric_config, echo.ric_config);
      EXPECT_DOUBLE_EQ(m.echo.stamp_s, echo.stamp_s);
    }
    odometry += m.kind == BagTopicKind::Odometry;
  }
  EXPECT_EQ(radar, 1);
  EXPECT_EQ(odometry, 2);
  std::filesystem::remove(bag);
}

}  // namespace
}  // namespace omni
