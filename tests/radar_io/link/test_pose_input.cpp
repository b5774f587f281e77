// Pose lines, pose matching by interpolation, the pose input over UDP and TCP, and the
// PosedSource that pairs a pose-less sweep feed with it (the USB kit's path).
#include <arpa/inet.h>
#include <gtest/gtest.h>

#include <algorithm>

#include <netinet/in.h>
#include <sys/socket.h>
#include <atomic>

#include <chrono>
#include <thread>

#include "radar_io/link/pose_input.hpp"
#include "radar_io/link/posed_source.hpp"
#include "radar_io/link/socket.hpp"
#include "radar_io/pose/lines.hpp"
#include "radar_io/pose/stream.hpp"

namespace omni {
namespace {

PoseSample pose_at(double t, double x, double yaw_rad) {
  PoseSample p;
  p.stamp_s = t;
  p.p_frame_base = Vec3(x, 0.0, 0.0);
  p.q_frame_base = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()));
  return p;
}

TEST(PoseLines, ParsesAndFormatsBothForms) {
  const PoseLineResult a = parse_pose_line("1700000000.25 odom 1 2 0.5 0 0 0.7071067811865476 0.7071067811865476");
  ASSERT_TRUE(a.pose) << a.error;
  EXPECT_EQ(a.pose->stamp_s, 1700000000.25);
  EXPECT_EQ(a.pose->frame_id, "odom");
  EXPECT_EQ(a.pose->p_frame_base, Vec3(1, 2, 0.5));
  EXPECT_FALSE(a.pose->twist);
  const PoseLineResult b = parse_pose_line("\t5 map 0 0 0 0 0 0 1  0.2 0 0 0 0 0.1\r");
  ASSERT_TRUE(b.pose) << b.error;
  ASSERT_TRUE(b.pose->twist);
  EXPECT_EQ(b.pose->twist->v_base_mps.x(), 0.2);
  EXPECT_EQ(b.pose->twist->w_base_rps.z(), 0.1);
  const PoseLineResult c = parse_pose_line(format_pose_line(*b.pose));
  ASSERT_TRUE(c.pose);
  EXPECT_EQ(c.pose->stamp_s, b.pose->stamp_s);
  EXPECT_EQ(c.pose->q_frame_base.coeffs(), b.pose->q_frame_base.coeffs());
  EXPECT_EQ(c.pose->twist->w_base_rps, b.pose->twist->w_base_rps);
}

TEST(PoseLines, RejectsBadLinesNamingTheField) {
  EXPECT_FALSE(parse_pose_line("").pose);
  EXPECT_TRUE(parse_pose_line("# a comment").error.empty());
  EXPECT_EQ(parse_pose_line("1 odom 1 2 3").error.rfind("5 fields", 0), 0u);
  EXPECT_EQ(parse_pose_line("1 odom 1 2 zz 0 0 0 1").error, "field z: 'zz' is not a finite number");
  EXPECT_EQ(parse_pose_line("1 odom 1 2 3 0 0 0 1 0 0 nan 0 0 0").error, "field vz: 'nan' is not a finite number");
  EXPECT_EQ(parse_pose_line("1 odom 1 2 3 0 0 0 2").error.rfind("qx qy qz qw: not a unit quaternion", 0), 0u);
}

TEST(PoseStream, InterpolatesBetweenNeighboursAndIsExactAtTheirStamps) {
  PoseStream s;
  ASSERT_TRUE(s.add(pose_at(10.0, 0.0, 0.0)));
  ASSERT_TRUE(s.add(pose_at(10.2, 1.0, 0.4)));
  Iso3 T;
  ASSERT_EQ(s.lookup(10.05, T), PoseMatch::Found);
  EXPECT_NEAR(T.translation().x(), 0.25, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(T.linear()).angle(), 0.1, 1e-12);
  ASSERT_EQ(s.lookup(10.2, T), PoseMatch::Found);
  EXPECT_TRUE(T.isApprox(pose_at(10.2, 1.0, 0.4).T_frame_base(), 0.0));
  EXPECT_EQ(s.lookup(10.3, T), PoseMatch::NotYet);
  EXPECT_EQ(s.lookup(9.9, T), PoseMatch::BeforeFirst);
}

TEST(PoseStream, DropsRepeatsOldPosesOtherFramesAndGaps) {
  PoseMatchOptions o;
  o.max_gap_s = 0.5;
  PoseStream s(o);
  EXPECT_TRUE(s.add(pose_at(1.0, 0.0, 0.0)));
  EXPECT_FALSE(s.add(pose_at(1.001, 0.0, 0.0)));  // same values 1 ms later: the driver's repeat
  EXPECT_FALSE(s.add(pose_at(0.5, 0.2, 0.0)));    // older
  PoseSample other = pose_at(1.1, 0.1, 0.0);
  other.frame_id = "map";
  EXPECT_FALSE(s.add(other));
  EXPECT_TRUE(s.add(pose_at(2.0, 1.0, 0.0)));
  Iso3 T;
  EXPECT_EQ(s.lookup(1.5, T), PoseMatch::Gap);
  const PoseStreamStats st = s.stats();
  EXPECT_EQ(st.accepted, 2);
  EXPECT_EQ(st.duplicates, 1);
  EXPECT_EQ(st.out_of_order, 1);
  EXPECT_EQ(st.wrong_frame, 1);
  EXPECT_EQ(st.frame_id, "odom");
}

TEST(PoseStream, WaitForReturnsWhenALaterPoseArrives) {
  PoseStream s;
  s.add(pose_at(1.0, 0.0, 0.0));
  std::thread feeder([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    s.add(pose_at(1.1, 1.0, 0.0));
  });
  Iso3 T;
  EXPECT_EQ(s.wait_for(1.05, T), PoseMatch::Found);
  feeder.join();
  EXPECT_NEAR(T.translation().x(), 0.5, 1e-12);
}

void send_udp(std::uint16_t port, const std::string& text) {
  const net::Socket s(::socket(AF_INET, SOCK_DGRAM, 0));
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::sendto(s.fd(), text.data(), text.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to),
            static_cast<ssize_t>(text.size()));
}

// Waits (bounded) until pred() holds.
template <class Pred>
bool eventually(Pred pred) {
  for (int i = 0; i < 500 && !pred(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return pred();
}

TEST(PoseInput, UdpDatagramsFeedTheStreamAndBadLinesAreCounted) {
  PoseStream stream;
  PoseInput input("udp:127.0.0.1:0", stream);
  ASSERT_GT(input.udp_port(), 0);
  send_udp(input.udp_port(), "1.0 odom 0 0 0 0 0 0 1\n1.1 odom 0.1 0 0 0 0 0 1");
  send_udp(input.udp_port(), "1.2 odom 0.2 0 0 not a pose");
  ASSERT_TRUE(eventually([&] { return input.link_status().packets == 2 && input.link_status().rejected == 1; }));
  Iso3 T;
  EXPECT_EQ(stream.lookup(1.05, T), PoseMatch::Found);
  EXPECT_NEAR(T.translation().x(), 0.05, 1e-12);
  EXPECT_NE(input.link_status().last_error.find("pose line rejected"), std::string::npos);
}

TEST(PoseInput, TcpReconnectsAfterTheServerDrops) {
  net::Socket listener = net::listen_tcp(net::parse_endpoint("127.0.0.1:0"));
  const std::uint16_t port = net::local_port(listener);
  PoseStream stream;
  PoseInput input("tcp:127.0.0.1:" + std::to_string(port), stream);
  std::string error;
  for (int round = 0; round < 2; ++round) {
    net::Socket c = net::accept_tcp(listener, 5.0);
    ASSERT_TRUE(c.valid());
    const std::string lines = std::to_string(round) + ".0 odom 0 0 0 0 0 0 1\n" + std::to_string(round) + ".5 odom 1 0";
    const std::string rest = " 0 0 0 0 1\n";  // a line split across two writes
    ASSERT_TRUE(net::send_all(c, {reinterpret_cast<const std::uint8_t*>(lines.data()), lines.size()}, 1.0, error));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(net::send_all(c, {reinterpret_cast<const std::uint8_t*>(rest.data()), rest.size()}, 1.0, error));
    ASSERT_TRUE(eventually([&] { return input.link_status().packets == 2 * (round + 1); }));
    if (round == 1) {  // while the second connection is still open
      const LinkStatus s = input.link_status();
      EXPECT_EQ(s.reconnects, 1);
      EXPECT_EQ(s.disconnects, 1);
      EXPECT_TRUE(s.connected);
      EXPECT_EQ(s.rejected, 0);
    }
  }
  EXPECT_EQ(stream.stats().accepted, 4);
}

// A pose-less feed of sweeps at fixed stamps.
class FakeFeed : public SweepFeed {
 public:
  explicit FakeFeed(std::vector<double> stamps) : stamps_(std::move(stamps)) {}
  std::optional<StampedSweep> next() override {
    if (stop_ || i_ >= stamps_.size()) return std::nullopt;
    StampedSweep s;
    s.stamp_s = stamps_[i_++];
    s.profile.bin_m = 0.02;
    s.profile.rx1_up.assign(4, {1.0f, 0.0f});
    return s;
  }
  void request_stop() override { stop_ = true; }
  std::string describe() const override { return "fake"; }

 private:
  std::vector<double> stamps_;
  std::size_t i_ = 0;
  std::atomic<bool> stop_{false};
};

TEST(PosedSource, PairsSweepsWithInterpolatedPosesAndCountsTheRest) {
  PoseMatchOptions match;
  match.wait_s = 0.2;
  PosedSource source(std::make_unique<FakeFeed>(std::vector<double>{0.5, 1.05, 1.15, 5.0}), "udp:127.0.0.1:0", match);
  send_udp(source.pose_udp_port(), "1.0 odom 0 0 0 0 0 0 1\n1.1 odom 1 0 0 0 0 0 1\n1.2 odom 2 0 0 0 0 0 1\n");
  ASSERT_TRUE(eventually([&] { return source.link_status().counters["pose_lines"] == 3; }));
  std::vector<Frame> frames;
  while (auto f = source.next()) frames.push_back(std::move(*f));
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].stamp_s, 1.05);
  EXPECT_NEAR(frames[0].T_world_base.translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(frames[1].T_world_base.translation().x(), 1.5, 1e-12);
  const LinkStatus s = source.link_status();
  EXPECT_EQ(s.counters.at("sweeps_before_first_pose"), 1);
  EXPECT_EQ(s.counters.at("sweeps_pose_timeout"), 1);
  EXPECT_EQ(s.sweeps_without_pose, 2);
  EXPECT_EQ(source.describe(), "fake + poses udp:127.0.0.1:0");
}

// A feed that, like the kit, acquires a sweep every 5 ms and stamps it with the host clock.
class ClockedFeed : public SweepFeed {
 public:
  std::optional<StampedSweep> next() override {
    if (stop_ || n_ >= kSweeps) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    StampedSweep s;
    s.stamp_s = now_s();
    s.profile.bin_m = 0.02;
    s.profile.rx1_up.assign(4, {1.0f, 0.0f});
    ++n_;
    return s;
  }
  void request_stop() override { stop_ = true; }
  std::string describe() const override { return "clocked"; }
  static double now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  int acquired() const { return n_; }
  static constexpr int kSweeps = 200;

 private:
  std::atomic<int> n_{0};
  std::atomic<bool> stop_{false};
};

TEST(PosedSource, WaitingForPosesDoesNotStallTheAcquisitions) {
  // Each pose is sent only once the feed has acquired 10 more sweeps, stamped after them. Read on
  // the caller's thread, the feed would not be polled while a sweep waits for the pose after it,
  // so that pose would never come: the sweeps would time out. On its own thread the feed runs on
  // and every sweep is paired. No clock decides: the waits are for events (generous time-outs).
  PoseMatchOptions match;
  match.wait_s = 30.0;
  match.max_gap_s = 60.0;
  auto feed = std::make_unique<ClockedFeed>();
  const ClockedFeed& clocked = *feed;
  PosedSource source(std::move(feed), "udp:127.0.0.1:0", match);
  const auto pose_at = [&](double stamp_s, int i) {
    send_udp(source.pose_udp_port(), std::to_string(stamp_s) + " odom " + std::to_string(0.01 * i) + " 0 0 0 0 0 1\n");
  };
  pose_at(ClockedFeed::now_s() - 1.0, 0);  // before any sweep
  std::atomic<bool> done{false};
  std::thread poses([&] {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    for (int i = 1; !done && std::chrono::steady_clock::now() < give_up; ++i) {
      const int want = std::min(10 * i, ClockedFeed::kSweeps);
      while (!done && clocked.acquired() < want && std::chrono::steady_clock::now() < give_up)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      pose_at(ClockedFeed::now_s(), i);
      if (want == ClockedFeed::kSweeps) break;
    }
  });
  std::vector<Frame> frames;
  while (auto f = source.next()) frames.push_back(std::move(*f));
  done = true;
  poses.join();
  const LinkStatus s = source.link_status();
  EXPECT_EQ(frames.size(), static_cast<std::size_t>(ClockedFeed::kSweeps));
  EXPECT_EQ(s.sweeps_without_pose, 0);
  EXPECT_EQ(s.counters.at("sweeps_dropped_queue_full"), 0);
}

}  // namespace
}  // namespace omni
