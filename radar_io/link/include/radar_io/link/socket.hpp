#pragma once
// Thin POSIX socket helpers for the radar link and the pose input: endpoints, TCP connect /
// listen / accept, UDP bind, and reads and writes with timeouts. Expected failures (refused,
// timed out, closed) are return values; a socket that cannot be created or bound throws.

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace omni::net {

// A socket could not be created, bound or listened on; what() names the endpoint.
class SocketError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Endpoint {
  std::string host;  // name or numeric address; "[::1]" style brackets already removed
  std::uint16_t port = 0;

  std::string str() const;  // "HOST:PORT"
};

// "HOST:PORT", "[V6ADDR]:PORT", ":PORT" or "PORT" (the last two take default_host). Throws
// std::invalid_argument naming `text` for a missing or bad port (0 allowed: any free port).
Endpoint parse_endpoint(const std::string& text, const std::string& default_host = "127.0.0.1");

// An owned file descriptor (move-only); closed on destruction.
class Socket {
 public:
  Socket() = default;
  explicit Socket(int fd) : fd_(fd) {}
  Socket(Socket&& other) noexcept : fd_(other.release()) {}
  Socket& operator=(Socket&& other) noexcept;
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  ~Socket() { close(); }

  bool valid() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  int release();
  void close();
  // shutdown(SHUT_RDWR): a peer sees the end of the stream, a blocked read here returns.
  void shutdown() const;

 private:
  int fd_ = -1;
};

// A connected TCP socket (TCP_NODELAY), or an invalid one with `error` set (refused, timed out
// after timeout_s, host not found).
Socket connect_tcp(const Endpoint& to, double timeout_s, std::string& error);

// A listening TCP socket (SO_REUSEADDR). Throws SocketError when it cannot be bound.
Socket listen_tcp(const Endpoint& at, int backlog = 4);

// A UDP socket bound to `at`. Throws SocketError when it cannot be bound.
Socket bind_udp(const Endpoint& at);

// The local port a socket is bound to (the real one after binding port 0).
std::uint16_t local_port(const Socket& socket);

// The next connection on `listener` within timeout_s (TCP_NODELAY), or an invalid socket.
Socket accept_tcp(const Socket& listener, double timeout_s);

enum class IoStatus { Data, Timeout, Closed, Error };

// Waits up to timeout_s for data and reads at most buffer.size() bytes into `buffer` (`n` set on
// Data). Closed = the peer ended the stream; Error: `error` holds the reason.
IoStatus receive_some(const Socket& socket, std::span<std::uint8_t> buffer, double timeout_s, std::size_t& n,
                      std::string& error);

// Writes all of bytes, waiting up to timeout_s for room each time the socket is full. False when
// the peer is gone, an error occurs or the timeout passes (`error` says which).
bool send_all(const Socket& socket, std::span<const std::uint8_t> bytes, double timeout_s, std::string& error);

}  // namespace omni::net
