#pragma once
// Free loopback ports, UDP pose lines and the wall clock, for tests that start servers and feed them.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace omni::test {

// A loopback port of `type` (SOCK_STREAM, SOCK_DGRAM) nobody uses right now (bound and
// released); 0 on failure.
inline std::uint16_t free_loopback_port(int type) {
  const int fd = ::socket(AF_INET, type, 0);
  if (fd < 0) return 0;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  ::close(fd);
  return ok ? ntohs(a.sin_port) : 0;
}

// A TCP port of 127.0.0.1 nobody listens on right now; 0 on failure.
inline std::uint16_t free_tcp_port() {
  return free_loopback_port(SOCK_STREAM);
}

// A UDP port of 127.0.0.1 nobody uses right now; 0 on failure.
inline std::uint16_t free_udp_port() {
  return free_loopback_port(SOCK_DGRAM);
}

// Seconds since the epoch on the system clock (the host's wall time, as a robot driver stamps).
inline double wall_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Sends `text` as one UDP datagram to 127.0.0.1:port; the bytes sent, -1 on failure.
inline long send_udp_loopback(std::uint16_t port, const std::string& text) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return -1;
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const long sent = ::sendto(fd, text.data(), text.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  ::close(fd);
  return sent;
}

// Pose lines (docs/command-line.md, pose input) of a robot driving along x at speed_mps since
// t0_s: one per 10 ms from next_s up to until_s; next_s advances past the last line.
inline std::string odom_lines_along_x(double& next_s, double until_s, double t0_s, double speed_mps) {
  std::string lines;
  for (; next_s < until_s; next_s += 0.01) {
    char line[96];
    std::snprintf(line, sizeof line, "%.6f odom %.6f 0 0 0 0 0 1\n", next_s, speed_mps * (next_s - t0_s));
    lines += line;
  }
  return lines;
}

}  // namespace omni::test
