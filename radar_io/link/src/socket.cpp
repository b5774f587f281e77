#include "radar_io/link/socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <memory>

namespace omni::net {
namespace {

int poll_ms(double timeout_s) {
  if (!(timeout_s > 0.0)) return 0;
  return static_cast<int>(std::min(std::ceil(timeout_s * 1000.0), 2.0e9));
}

std::string errno_text(int err) {
  return std::strerror(err);
}

// Addresses of an endpoint (numeric or resolved), or nullptr with `error` set.
std::unique_ptr<addrinfo, void (*)(addrinfo*)> resolve(const Endpoint& e, int socktype, bool passive,
                                                       std::string& error) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = socktype;
  hints.ai_flags = passive ? AI_PASSIVE : 0;
  addrinfo* list = nullptr;
  const std::string port = std::to_string(e.port);
  const int rc = ::getaddrinfo(e.host.empty() ? nullptr : e.host.c_str(), port.c_str(), &hints, &list);
  if (rc != 0) {
    error = "cannot resolve '" + e.host + "': " + ::gai_strerror(rc);
    return {nullptr, ::freeaddrinfo};
  }
  return {list, ::freeaddrinfo};
}

void set_nodelay(int fd) {
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

Socket bind_socket(const Endpoint& at, int socktype) {
  std::string error;
  auto list = resolve(at, socktype, true, error);
  if (!list) throw SocketError(at.str() + ": " + error);
  int last_err = 0;
  for (addrinfo* a = list.get(); a; a = a->ai_next) {
    Socket s(::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol));
    if (!s.valid()) {
      last_err = errno;
      continue;
    }
    const int one = 1;
    ::setsockopt(s.fd(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (::bind(s.fd(), a->ai_addr, a->ai_addrlen) == 0) return s;
    last_err = errno;
  }
  throw SocketError("cannot bind " + at.str() + ": " + errno_text(last_err));
}

}  // namespace

std::string Endpoint::str() const {
  const bool v6 = host.find(':') != std::string::npos;
  return (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

Endpoint parse_endpoint(const std::string& text, const std::string& default_host) {
  Endpoint e;
  std::string port;
  if (text.starts_with('[')) {
    const auto close = text.find(']');
    if (close == std::string::npos || close + 1 >= text.size() || text[close + 1] != ':')
      throw std::invalid_argument("'" + text + "': expected [ADDRESS]:PORT");
    e.host = text.substr(1, close - 1);
    port = text.substr(close + 2);
  } else if (const auto colon = text.rfind(':'); colon != std::string::npos) {
    e.host = text.substr(0, colon);
    port = text.substr(colon + 1);
  } else {
    port = text;
  }
  if (e.host.empty()) e.host = default_host;
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || ec != std::errc() || end != port.data() + port.size() || value > 65535)
    throw std::invalid_argument("'" + text + "': expected HOST:PORT with a port in 0..65535");
  e.port = static_cast<std::uint16_t>(value);
  return e;
}

Socket& Socket::operator=(Socket&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = other.release();
  }
  return *this;
}

int Socket::release() {
  const int fd = fd_;
  fd_ = -1;
  return fd;
}

void Socket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void Socket::shutdown() const {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);
}

Socket connect_tcp(const Endpoint& to, double timeout_s, std::string& error) {
  auto list = resolve(to, SOCK_STREAM, false, error);
  if (!list) return {};
  for (addrinfo* a = list.get(); a; a = a->ai_next) {
    Socket s(::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, a->ai_protocol));
    if (!s.valid()) {
      error = "socket: " + errno_text(errno);
      continue;
    }
    if (::connect(s.fd(), a->ai_addr, a->ai_addrlen) != 0) {
      if (errno != EINPROGRESS) {
        error = "connect to " + to.str() + ": " + errno_text(errno);
        continue;
      }
      pollfd p{s.fd(), POLLOUT, 0};
      if (::poll(&p, 1, poll_ms(timeout_s)) <= 0) {
        error = "connect to " + to.str() + ": timed out";
        continue;
      }
      int err = 0;
      socklen_t len = sizeof err;
      ::getsockopt(s.fd(), SOL_SOCKET, SO_ERROR, &err, &len);
      if (err != 0) {
        error = "connect to " + to.str() + ": " + errno_text(err);
        continue;
      }
    }
    ::fcntl(s.fd(), F_SETFL, ::fcntl(s.fd(), F_GETFL) & ~O_NONBLOCK);
    set_nodelay(s.fd());
    error.clear();
    return s;
  }
  return {};
}

Socket listen_tcp(const Endpoint& at, int backlog) {
  Socket s = bind_socket(at, SOCK_STREAM);
  if (::listen(s.fd(), backlog) != 0) throw SocketError("cannot listen on " + at.str() + ": " + errno_text(errno));
  return s;
}

Socket bind_udp(const Endpoint& at) {
  return bind_socket(at, SOCK_DGRAM);
}

std::uint16_t local_port(const Socket& socket) {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  if (::getsockname(socket.fd(), reinterpret_cast<sockaddr*>(&addr), &len) != 0) return 0;
  if (addr.ss_family == AF_INET) return ntohs(reinterpret_cast<sockaddr_in*>(&addr)->sin_port);
  if (addr.ss_family == AF_INET6) return ntohs(reinterpret_cast<sockaddr_in6*>(&addr)->sin6_port);
  return 0;
}

Socket accept_tcp(const Socket& listener, double timeout_s) {
  pollfd p{listener.fd(), POLLIN, 0};
  if (::poll(&p, 1, poll_ms(timeout_s)) <= 0) return {};
  Socket s(::accept4(listener.fd(), nullptr, nullptr, SOCK_CLOEXEC));
  if (s.valid()) set_nodelay(s.fd());
  return s;
}

IoStatus receive_some(const Socket& socket, std::span<std::uint8_t> buffer, double timeout_s, std::size_t& n,
                      std::string& error) {
  pollfd p{socket.fd(), POLLIN, 0};
  const int rc = ::poll(&p, 1, poll_ms(timeout_s));
  if (rc == 0) return IoStatus::Timeout;
  if (rc < 0) {
    if (errno == EINTR) return IoStatus::Timeout;
    error = "poll: " + errno_text(errno);
    return IoStatus::Error;
  }
  const ssize_t got = ::recv(socket.fd(), buffer.data(), buffer.size(), 0);
  if (got > 0) {
    n = static_cast<std::size_t>(got);
    return IoStatus::Data;
  }
  if (got == 0) return IoStatus::Closed;
  if (errno == EINTR || errno == EAGAIN) return IoStatus::Timeout;
  if (errno == ECONNRESET) return IoStatus::Closed;
  error = "recv: " + errno_text(errno);
  return IoStatus::Error;
}

bool send_all(const Socket& socket, std::span<const std::uint8_t> bytes, double timeout_s, std::string& error) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    pollfd p{socket.fd(), POLLOUT, 0};
    const int rc = ::poll(&p, 1, poll_ms(timeout_s));
    if (rc == 0) {
      error = "send: timed out";
      return false;
    }
    if (rc < 0 && errno != EINTR) {
      error = "poll: " + errno_text(errno);
      return false;
    }
    if (rc < 0) continue;
    const ssize_t n = ::send(socket.fd(), bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      error = "send: " + errno_text(errno);
      return false;
    }
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace omni::net
