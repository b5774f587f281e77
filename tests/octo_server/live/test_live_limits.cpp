// The live HTTP server against slow and too many clients (issue 18 item 3): a request whose
// headers trickle in, or whose body never ends, is cut off once http.read_timeout_s has passed
// (however steadily it trickles: the deadline is per request, not per read); connections beyond
// http.max_connections get 503 at once, and are served again when the others have gone.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>

#include <chrono>
#include <thread>

#include "radar_io/link/socket.hpp"
#include "support/live_http_fixture.hpp"

// Last: httplib.h pulls in <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace omni {
namespace {

using Clock = std::chrono::steady_clock;

net::Socket connect_to(std::uint16_t port) {
  std::string error;
  net::Socket s = net::connect_tcp(net::parse_endpoint("127.0.0.1:" + std::to_string(port)), 30.0, error);
  EXPECT_TRUE(s.valid()) << error;
  return s;
}

bool send_text(const net::Socket& s, const std::string& text) {
  std::string error;
  return net::send_all(s, {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}, 5.0, error);
}

// What the server sent until it closed the connection (waiting up to timeout_s for the close).
struct Ending {
  std::string reply;
  bool closed = false;
};
Ending read_until_closed(const net::Socket& s, double timeout_s) {
  Ending e;
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  std::vector<std::uint8_t> buffer(4096);
  while (Clock::now() < end) {
    std::size_t n = 0;
    std::string error;
    const net::IoStatus st = net::receive_some(s, buffer, 0.1, n, error);
    if (st == net::IoStatus::Data) e.reply.append(buffer.begin(), buffer.begin() + static_cast<long>(n));
    if (st == net::IoStatus::Closed || st == net::IoStatus::Error) {
      e.closed = true;
      break;
    }
  }
  return e;
}

// Waits (up to a generous 60 s) until pred() holds.
template <class Pred>
bool eventually(Pred pred) {
  const auto end = Clock::now() + std::chrono::seconds(60);
  while (Clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred();
}

class LiveLimits : public test::LiveServerFixture {};

TEST_F(LiveLimits, TrickledHeadersAreCutOffAfterTheReadTimeout) {
  start("127.0.0.1", {"http.read_timeout_s=1"});
  net::Socket s = connect_to(port_);
  const auto t0 = Clock::now();
  ASSERT_TRUE(send_text(s, "GET /status HTTP/1.1\r\nHost: x\r\n"));
  // A header byte every 50 ms, each well within any per-read timeout; 600 of them would take
  // 30 s. The server must close before the last.
  bool cut_off = false;
  for (int i = 0; i < 600 && !cut_off; ++i) {
    if (!send_text(s, "X")) {
      cut_off = true;
      break;
    }
    pollfd p{s.fd(), POLLIN, 0};
    if (::poll(&p, 1, 50) > 0) cut_off = true;  // a reply or the close
  }
  ASSERT_TRUE(cut_off) << "the server still read the trickle after 30 s";
  const double held_s = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_GE(held_s, 1.0);  // not before the timeout (a timer never fires early)
  const Ending e = read_until_closed(s, 60);
  EXPECT_TRUE(e.closed);
  EXPECT_EQ(e.reply.find("200 OK"), std::string::npos) << e.reply;
  EXPECT_TRUE(eventually([&] { return http_->connection_counts().timed_out >= 1; }));
}

TEST_F(LiveLimits, ABodyThatNeverEndsGets408AndChangesNothing) {
  start("127.0.0.1", {"http.read_timeout_s=1"});
  net::Socket s = connect_to(port_);
  ASSERT_TRUE(send_text(s, "POST /reset HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\n{\"a\": "));
  const Ending e = read_until_closed(s, 60);
  EXPECT_TRUE(e.closed);
  EXPECT_EQ(e.reply.rfind("HTTP/1.1 408", 0), 0u) << e.reply;
  EXPECT_NE(e.reply.find("http.read_timeout_s"), std::string::npos) << e.reply;
  // The reset never ran: the known voxel is still there.
  EXPECT_TRUE(map_->read([](const RadarMap& m) { return m.tree().search(1.01, 2.01, 0.11) != nullptr; }));
  EXPECT_GE(http_->connection_counts().timed_out, 1);
}

TEST_F(LiveLimits, AConnectionThatSendsNothingIsClosed) {
  start("127.0.0.1", {"http.read_timeout_s=1"});
  net::Socket s = connect_to(port_);
  const Ending e = read_until_closed(s, 60);
  EXPECT_TRUE(e.closed);
  EXPECT_EQ(e.reply, "");
}

TEST_F(LiveLimits, ConnectionsBeyondTheLimitGet503UntilOthersGo) {
  start("127.0.0.1", {"http.max_connections=2", "http.read_timeout_s=600"});
  // Two slow clients hold both connections (headers unfinished).
  std::vector<net::Socket> slow;
  for (int i = 0; i < 2; ++i) {
    slow.push_back(connect_to(port_));
    ASSERT_TRUE(send_text(slow.back(), "GET /status HTTP/1.1\r\n"));
  }
  ASSERT_TRUE(eventually([&] { return http_->connection_counts().active == 2; }));
  httplib::Client client("127.0.0.1", port_);
  client.set_read_timeout(60, 0);
  auto res = client.Get("/status");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 503);
  EXPECT_NE(res->body.find("http.max_connections"), std::string::npos) << res->body;
  EXPECT_EQ(res->get_header_value("Connection"), "close");
  EXPECT_EQ(http_->connection_counts().refused, 1);
  // The slow ones still get their answer when they finish.
  ASSERT_TRUE(send_text(slow[0], "Host: x\r\nConnection: close\r\n\r\n"));
  const Ending done = read_until_closed(slow[0], 60);
  EXPECT_EQ(done.reply.rfind("HTTP/1.1 200", 0), 0u) << done.reply;
  slow.clear();
  ASSERT_TRUE(eventually([&] { return http_->connection_counts().active == 0; }));
  httplib::Client again("127.0.0.1", port_);
  auto ok = again.Get("/status");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
  const nlohmann::json j = nlohmann::json::parse(ok->body);
  EXPECT_EQ(j["http"]["refused"], 1);
  EXPECT_EQ(j["http"]["max_connections"], 2);
  EXPECT_EQ(j["http"]["peak"], 2);
}

// Kept-alive connections serve several requests each; stop() returns with clients still
// connected (idle and mid-request).
TEST_F(LiveLimits, KeepAliveServesManyAndStopDoesNotWaitForClients) {
  start("127.0.0.1", {"http.read_timeout_s=600"});
  httplib::Client client("127.0.0.1", port_);
  client.set_keep_alive(true);
  for (int i = 0; i < 20; ++i) {
    auto res = client.Get("/status");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200);
  }
  EXPECT_EQ(http_->connection_counts().accepted, 1);
  net::Socket slow = connect_to(port_);
  ASSERT_TRUE(send_text(slow, "GET /status HTTP/1.1\r\n"));
  ASSERT_TRUE(eventually([&] { return http_->connection_counts().active == 2; }));
  http_->stop();  // must not wait for the 600 s read timeout (the test's own timeout is far less)
  EXPECT_TRUE(read_until_closed(slow, 60).closed);
}

}  // namespace
}  // namespace omni
