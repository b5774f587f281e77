#pragma once
// Free loopback ports and the wall clock, for tests that start servers and stamp messages.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>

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

}  // namespace omni::test
