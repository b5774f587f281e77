// The kit as a ROS driver (`--source usb ... --ros-publish-raw`): the emulated kit
// (tests/support/usb_kit/, under umockdev-wrapper) streams, octo_server publishes its radar messages
// as omniradar/RadarEcho on a master of the test's own, Debian's `rosbag record` writes them, and the
// project's bag reader reads that bag back: the messages equal those octo_server's own --record bag
// holds of the same run (what the kit sent).

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "radar_io/bag/reader.hpp"
#include "support/process_helper.hpp"
#include "support/ros_master.hpp"
#include "support/usb_kit/umockdev_kit.hpp"

namespace omni {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::vector<RadarEcho> radar_messages(const std::string& path) {
  BagOptions o;
  BagReader reader(path, o);
  std::vector<RadarEcho> out;
  BagMessage m;
  while (reader.next(m))
    if (m.kind == BagTopicKind::Radar) out.push_back(m.echo);
  return out;
}

bool same(const RadarEcho& a, const RadarEcho& b) {
  return a.stamp_s == b.stamp_s && a.ric_config == b.ric_config && a.n_sweeps == b.n_sweeps &&
         a.t_sweep_s == b.t_sweep_s && a.packed_echo == b.packed_echo;
}

// Each test: a fresh folder named for it, and a rosmaster of its own on a free port (its own
// ROS_MASTER_URI and ROS_HOME).
class RosUsbDriver : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::path(OMNI_BINARY_DIR) / "test_data" /
          (std::string("RosUsbDriver.") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::uint16_t port = test::free_tcp_port();
    ASSERT_NE(port, 0);
    test::use_ros_master(port, dir.string());
    std::string why;
    master = test::start_rosmaster(port, (dir / "master.log").string(), why);
    ASSERT_TRUE(master) << why;
  }
  fs::path dir;
  std::unique_ptr<test::ChildProcess> master;
};

TEST_F(RosUsbDriver, RosbagRecordOfTheKitsRadarTopicHoldsWhatTheKitSent) {
  test::UmockdevKit kit{test::KitModel{}};

  // rosbag record first: it subscribes before the driver advertises, so it gets every message.
  const std::string ros_bag = (dir / "ros.bag").string();
  auto record = std::make_unique<test::ChildProcess>(
      std::vector<std::string>{"/usr/bin/rosbag", "record", "-O", ros_bag, "/omniradar_node/radar_raw"},
      (dir / "record.log").string());
  const std::uint16_t pose_port = test::free_udp_port();
  std::vector<std::string> args =
      test::kit_server_command(std::string(OMNI_BINARY_DIR) + "/octo_server/apps/octo_server",
                               "udp:127.0.0.1:" + std::to_string(pose_port), (dir / "usb").string());
  args.insert(args.end(), {"--record", (dir / "direct.bag").string(), "--ros-publish-raw"});
  auto server = std::make_unique<test::ChildProcess>(args, (dir / "octo_server.log").string());
  ASSERT_GT(server->pid(), 0);

  // Poses along x at 0.2 m/s (the kit measures none); it streams for 2 s once rosbag record has
  // connected to the driver's topic.
  const double t0 = test::wall_now_s() - 1.0;
  double sent_until = t0;
  const auto deadline = std::chrono::steady_clock::now() + 300s;  // a hang guard, never a speed limit
  std::optional<std::chrono::steady_clock::time_point> connected_at;
  while (!connected_at || std::chrono::steady_clock::now() - *connected_at < 2s) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << server->log() << record->log();
    ASSERT_EQ(server->wait(0.0), -1) << "octo_server ended: " << server->log();
    const std::string lines = test::odom_lines_along_x(sent_until, test::wall_now_s() + 0.5, t0, 0.2);
    if (!lines.empty()) test::send_udp_loopback(pose_port, lines);
    // rosbag record writes ros.bag.active from its first message on.
    std::error_code ec;
    if (!connected_at && fs::file_size(ros_bag + ".active", ec) > 20000 && !ec)
      connected_at = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(20ms);
  }
  server->signal(SIGTERM);
  ASSERT_EQ(server->wait(300), 0) << server->log();
  EXPECT_NE(server->log().find("ros: /octo_server publishing /omniradar_node/radar_raw (omniradar/RadarEcho)"),
            std::string::npos)
      << server->log();
  record->signal(SIGINT);
  record->wait(300);
  // The wrapper script may end before its recorder child has closed the bag (renamed from .active).
  const auto closed_by = std::chrono::steady_clock::now() + 300s;
  while (!fs::exists(ros_bag) || fs::exists(ros_bag + ".active")) {
    ASSERT_LT(std::chrono::steady_clock::now(), closed_by) << record->log();
    std::this_thread::sleep_for(50ms);
  }

  BagOptions o;
  BagReader reader(ros_bag, o);
  bool found = false;
  for (const BagTopicInfo& t : reader.topics())
    if (t.topic == "/omniradar_node/radar_raw") {
      found = true;
      EXPECT_EQ(t.datatype, "omniradar/RadarEcho");
      EXPECT_EQ(t.md5sum, "f452cab5a434d664e23178fbbb3e03ad");  // the contract's
    }
  EXPECT_TRUE(found);
  const std::vector<RadarEcho> sent = radar_messages((dir / "direct.bag").string());
  const std::vector<RadarEcho> got = radar_messages(ros_bag);
  RecordProperty("messages_rosbag", static_cast<int>(got.size()));
  RecordProperty("messages_kit", static_cast<int>(sent.size()));
  ASSERT_GT(got.size(), 20u) << sent.size() << " recorded by octo_server";
  // A run of consecutive messages of what octo_server received from the kit, byte for byte.
  std::size_t first = 0;
  while (first < sent.size() && sent[first].stamp_s != got.front().stamp_s) ++first;
  ASSERT_LT(first, sent.size()) << "rosbag's first message is not one the kit sent";
  // The topic may carry a few more at the end: the kit acquires on after --record's bag is closed.
  const std::size_t n = std::min(got.size(), sent.size() - first);
  for (std::size_t i = 0; i < n; ++i) ASSERT_TRUE(same(got[i], sent[first + i])) << "message " << i;
  // Everything after rosbag connected (allowing the messages before the connection was made).
  EXPECT_GE(n * 10, (sent.size() - first) * 9) << n << " of " << sent.size() - first;
  EXPECT_GT(sent.front().packed_echo.size(), 100u);
  record.reset();
  server.reset();
  master.reset();
  if (!HasFailure()) fs::remove_all(dir);  // the bags are large
}

// `--poses ros`: the kit's sweeps take their poses from tf. A rospy publisher drives the robot along x
// on /odom stamped with the host clock (as a robot's driver on the same machine); octo_server maps
// the emulated kit with them, and the report names the source and counts sweeps mapped.
TEST_F(RosUsbDriver, KitPosesComeFromTf) {
  test::UmockdevKit kit{test::KitModel{}};
  auto drive = std::make_unique<test::ChildProcess>(
      std::vector<std::string>{"/usr/bin/python3", std::string(OMNI_SOURCE_DIR) + "/tests/support/ros_probe.py",
                               "drive", "--speed", "0.2"},
      (dir / "drive.log").string());
  ASSERT_TRUE(drive->wait_for_log("(drive: publishing /odom)", 300)) << drive->log();
  std::vector<std::string> args = test::kit_server_command(
      std::string(OMNI_BINARY_DIR) + "/octo_server/apps/octo_server", "ros", (dir / "usb").string());
  auto server = std::make_unique<test::ChildProcess>(args, (dir / "octo_server.log").string());
  ASSERT_GT(server->pid(), 0);
  ASSERT_TRUE(server->wait_for_log("(RIC read-back)", 300)) << server->log();
  ASSERT_TRUE(server->wait_for_log("(poses from tf for the kit)", 300)) << server->log();
  std::this_thread::sleep_for(2500ms);  // the kit streams, the robot drives
  server->signal(SIGTERM);
  ASSERT_EQ(server->wait(300), 0) << server->log();
  drive->signal(SIGINT);
  drive->wait(300);
  std::ifstream in(dir / "usb_report.json");
  ASSERT_TRUE(in) << server->log();
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report["source"].get<std::string>(), "usb:RDK00042 + poses ros");
  EXPECT_GT(report["counts"]["frames"].get<long>(), 100) << report.dump(2);
  EXPECT_GT(report["counts"]["mapped"].get<long>(), 0) << report.dump(2);
  EXPECT_TRUE(fs::exists(dir / "usb.bt"));
  drive.reset();
  master.reset();
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace omni
