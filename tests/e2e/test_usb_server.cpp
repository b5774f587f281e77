// `usb[:SERIAL]` as octo_server opens it (octo_server/run/src/source_factory.cpp): the emulated kit
// (tests/support/usb_kit/) decoded by the raw chain and matched to poses from a pose input; the configuration keys of
// the kit; the errors the factory gives before touching USB.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "octo_server/config/loader.hpp"
#include "octo_server/run/source_factory.hpp"
#include "radar_io/link/posed_source.hpp"
#include "support/free_ports.hpp"
#include "support/usb_kit/umockdev_kit.hpp"

namespace omni {
namespace {

using test::KitModel;
using test::UmockdevKit;

void send_udp(std::uint16_t port, const std::string& text) {
  ASSERT_EQ(test::send_udp_loopback(port, text), static_cast<long>(text.size()));
}

class UsbConfig : public ::testing::Test {
 protected:
  std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("omni_test_usb_config_" + std::to_string(::getpid()) + ".yaml");
  AppConfig load(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
    std::ofstream(file) << yaml;
    return load_config(file, overrides);
  }
  void TearDown() override { std::filesystem::remove(file); }
};

TEST_F(UsbConfig, KitKeysWithDefaultsAndChecks) {
  const AppConfig d = load("radar:\n  t_sweep_s: 0.005\n");
  EXPECT_EQ(d.usb.n_sweeps, 1);
  EXPECT_EQ(d.usb.ric_config, "06-FE-00-69-60-7A-C0-00-00-00-00-2C-00-00-00-00-01-DC-64");
  EXPECT_EQ(d.usb.vco_table_file, "");
  const AppConfig c = load(
      "radar:\n  usb:\n    n_sweeps: 4\n    vco_table_file: curves/vco.txt\n    vco_enable_mask: 3\n"
      "    timeout_s: 0.5\n    reconnect_min_s: 0.2\n    reconnect_max_s: 4\n",
      {"radar.usb.ric_config=06FE0069607AC0000000002C0000000001DC65"});
  EXPECT_EQ(c.usb.n_sweeps, 4);
  EXPECT_EQ(c.usb.vco_table_file, (file.parent_path() / "curves/vco.txt").string());
  EXPECT_EQ(c.usb.vco_enable_mask, 3);
  EXPECT_DOUBLE_EQ(c.usb.timeout_s, 0.5);
  EXPECT_EQ(c.usb.ric_config, "06FE0069607AC0000000002C0000000001DC65");
  try {
    load("radar:\n  usb:\n    ric_config: 06-FE-00\n");
    FAIL() << "accepted a 3-byte RIC configuration";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "radar.usb.ric_config");
    EXPECT_NE(std::string(e.what()).find("expected 38 (19 bytes)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load("radar:\n  usb:\n    n_sweeps: 51\n"), ConfigError);
  EXPECT_THROW(load("radar:\n  usb:\n    reconnect_min_s: 5\n    reconnect_max_s: 1\n"), ConfigError);
}

TEST(UsbServer, NeedsAPoseInput) {
  AppConfig config;
  try {
    open_source("usb:RDK00042", config);
    FAIL() << "opened usb without poses";
  } catch (const SourceError& e) {
    EXPECT_NE(std::string(e.what()).find("--poses"), std::string::npos) << e.what();
  }
}

// The source half of the kit server: sweeps come out posed (mapping from the kit:
// UsbCommand.OctoServerMapsFromTheKit*).
TEST(UsbServer, GivesTheKitsSweepsTheirPosesFromThePoseInput) {
  UmockdevKit kit{KitModel{}};
  AppConfig config;
  config.radar.t_sweep_s = 1e-3;
  config.usb.n_sweeps = 2;
  config.usb.reset_hold_s = 0.01;
  config.poses_uri = "udp:127.0.0.1:0";
  config.live.pose_match.wait_s = 20.0;  // a hang guard: poses are sent below
  config.live.pose_match.keep_s = 60.0;
  std::vector<std::string> log;
  const auto source = open_source("usb:RDK00042", config, [&](const std::string& line) { log.push_back(line); });
  auto* posed = dynamic_cast<PosedSource*>(source.get());
  ASSERT_NE(posed, nullptr);
  EXPECT_EQ(source->describe(), "usb:RDK00042 + poses udp:127.0.0.1:0");
  ASSERT_FALSE(log.empty());
  EXPECT_NE(log.front().find("RIC read-back 06FE0069607AC0000000002C0000000001DC64"), std::string::npos);

  // The robot drives along x at 0.1 m/s; its odometry covers the next 40 s.
  const double t0 = test::wall_now_s() - 1.0;
  for (int block = 0; block < 16; ++block) {
    std::string lines;
    for (int i = 0; i < 50; ++i) {
      const double t = t0 + 0.05 * (block * 50 + i);
      char line[96];
      std::snprintf(line, sizeof line, "%.6f odom %.6f 0 0 0 0 0 1\n", t, 0.1 * (t - t0));
      lines += line;
    }
    send_udp(posed->pose_udp_port(), lines);
  }
  for (int i = 0; i < 3; ++i) {
    const auto frame = source->next();
    ASSERT_TRUE(frame);
    EXPECT_NEAR(frame->T_world_base.translation().x(), 0.1 * (frame->stamp_s - t0), 1e-4);
    EXPECT_GT(frame->profile.size(), 0);
    EXPECT_NEAR(frame->profile.bin_m, config.radar.range_resolution_m(), 1e-9);
  }
  const LinkStatus status = posed->link_status();
  EXPECT_TRUE(status.connected);
  EXPECT_GE(status.packets, 2);
  EXPECT_EQ(status.counters.at("usb_corrupt_headers"), 0);
  EXPECT_EQ(status.sweeps_without_pose, 0);
}

}  // namespace
}  // namespace omni
