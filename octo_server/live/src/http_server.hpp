#pragma once
// cpp-httplib's Server held against slow and too many clients (issue 18 item 3). Debian's
// cpp-httplib 0.11 times out each read on its own (a client trickling a byte every few seconds
// is served forever) and queues connections without bound; this subclass overrides its
// per-connection entry point (the one its SSLServer overrides) to give every request a total
// deadline for its line, headers and body, and feeds it a task queue that serves at most
// max_connections at once and answers the others 503 at once.

#include <atomic>
#include <chrono>
#include <cstddef>

#include "octo_server/live/http.hpp"

// Last: httplib.h pulls in <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace omni {

struct HttpLimits {
  double read_timeout_s = 10.0;   // a request's line, headers and body within this
  double write_timeout_s = 10.0;  // a reply's write makes progress within this
  double keep_alive_s = 5.0;      // an idle kept-alive connection closes after this
  int keep_alive_requests = 100;  // requests on one connection before it closes
  int max_connections = 64;       // connections served at once; more get 503
};

class GuardedServer : public httplib::Server {
 public:
  explicit GuardedServer(const HttpLimits& limits);

  HttpConnectionCounts counts() const;
  // Called from a handler: the connection closes after this reply (a request refused before its
  // body was read leaves that body unread).
  static void close_after_reply();
  // Called from a handler: whether the current request failed because its deadline passed.
  static bool request_timed_out();

  class Pool;

 private:
  bool process_and_close_socket(socket_t sock) override;
  // Answers 503 without reading the request, then closes.
  void refuse(socket_t sock);
  bool stopping() const { return svr_sock_ == INVALID_SOCKET; }

  HttpLimits limits_;
  std::atomic<long> accepted_{0}, refused_{0}, timed_out_{0};
  std::atomic<int> active_{0}, peak_{0};
};

}  // namespace omni
