// The octo_server command with `--source usb:RDK00042 --poses udp:...` against the emulated kit
// (tests/support/usb_kit/): the child process inherits umockdev's preload and testbed, so its libusb talks to
// this test's emulator. Poses stream in over UDP; SIGTERM ends the run and saves the map.

#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "support/free_ports.hpp"
#include "support/usb_kit/umockdev_kit.hpp"

extern char** environ;

namespace omni {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(UsbCommand, OctoServerMapsFromTheKitUntilSigterm) {
  test::UmockdevKit kit{test::KitModel{}};
  const fs::path dir = fs::temp_directory_path() / ("omni_usb_command_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path log = dir / "octo_server.log";
  const std::uint16_t port = test::free_udp_port();
  const std::string poses = "udp:127.0.0.1:" + std::to_string(port);
  std::vector<std::string> args = test::kit_server_command(
      std::string(OMNI_BINARY_DIR) + "/octo_server/apps/octo_server", poses, (dir / "usb").string());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &files, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&files);
  // Killed and reaped however the test leaves (an assertion returns early).
  struct Reaper {
    pid_t pid;
    bool reaped = false;
    ~Reaper() {
      if (reaped) return;
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  } reaper{pid};

  // The robot drives along x at 0.2 m/s; odometry lines every 10 ms, sent a little ahead.
  const double t0 = test::wall_now_s() - 1.0;
  double sent_until = t0;
  const auto deadline = std::chrono::steady_clock::now() + 60s;  // a hang guard
  std::optional<std::chrono::steady_clock::time_point> streaming_since;
  bool terminated = false;
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << read_file(log);
    const std::string lines = test::odom_lines_along_x(sent_until, test::wall_now_s() + 0.5, t0, 0.2);
    if (!lines.empty()) test::send_udp_loopback(port, lines);
    if (!streaming_since && read_file(log).find("RIC read-back") != std::string::npos)
      streaming_since = std::chrono::steady_clock::now();
    if (streaming_since && !terminated && std::chrono::steady_clock::now() - *streaming_since > 1500ms) {
      kill(pid, SIGTERM);
      terminated = true;
    }
    std::this_thread::sleep_for(20ms);
  }
  reaper.reaped = true;
  const std::string text = read_file(log);
  ASSERT_TRUE(WIFEXITED(status)) << text;
  EXPECT_EQ(WEXITSTATUS(status), 0) << text;
  EXPECT_NE(text.find("RIC read-back 06FE0069607AC0000000002C0000000001DC64"), std::string::npos) << text;
  const nlohmann::json report = nlohmann::json::parse(read_file(dir / "usb_report.json"));
  EXPECT_EQ(report["source"].get<std::string>(), "usb:RDK00042 + poses " + poses);
  EXPECT_GT(report["counts"]["frames"].get<long>(), 0) << report.dump(2);
  EXPECT_GT(report["counts"]["mapped"].get<long>(), 0) << report.dump(2);
  EXPECT_TRUE(fs::exists(dir / "usb.bt"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace omni
