#pragma once
// A ROS 1 master of a test's own: Debian's `rosmaster --core` on a free port, with ROS_MASTER_URI,
// ROS_HOME and ROS_LOG_DIR of this process (and so of its children) pointing at it and at the test's
// folder. Killed and reaped with the object (tests/support/process_helper.hpp).

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "support/free_ports.hpp"
#include "support/process_helper.hpp"

namespace omni::test {

// Whether something accepts connections on 127.0.0.1:port.
inline bool tcp_port_open(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(port);
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}

// Points this process's ROS environment at a master on `port` with its files below `dir`.
inline void use_ros_master(std::uint16_t port, const std::string& dir) {
  std::filesystem::create_directories(dir + "/ros_home");
  ::setenv("ROS_MASTER_URI", ("http://127.0.0.1:" + std::to_string(port)).c_str(), 1);
  ::setenv("ROS_HOME", (dir + "/ros_home").c_str(), 1);
  ::setenv("ROS_LOG_DIR", (dir + "/ros_home/log").c_str(), 1);
  ::setenv("ROS_HOSTNAME", "127.0.0.1", 1);
  ::unsetenv("ROS_IP");
  ::unsetenv("ROS_NAMESPACE");
}

// Starts rosmaster on `port` (log into `log`) and waits up to timeout_s until it listens; null
// (with `why` set) when it does not.
inline std::unique_ptr<ChildProcess> start_rosmaster(std::uint16_t port, const std::string& log, std::string& why,
                                                     double timeout_s = 120.0) {
  auto master = std::make_unique<ChildProcess>(
      std::vector<std::string>{"/usr/bin/rosmaster", "--core", "-p", std::to_string(port)}, log);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!tcp_port_open(port)) {
    if (master->pid() <= 0 || master->wait(0.05) != -1) {
      why = "rosmaster ended: " + master->log();
      return nullptr;
    }
    if (std::chrono::steady_clock::now() > end) {
      why = "rosmaster did not listen: " + master->log();
      return nullptr;
    }
  }
  return master;
}

}  // namespace omni::test
