#include "http_server.hpp"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

namespace omni {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kSliceMs = 100;  // blocking waits wake this often to notice stop()

// How the pool asks process_and_close_socket to treat the connection of the task it runs.
enum class Mode { Serve, Refuse, Drop };
thread_local Mode tl_mode = Mode::Serve;

// Per request, set by handlers and by the stream.
struct RequestFlags {
  bool close_after = false;
  bool timed_out = false;
};
thread_local RequestFlags* tl_request = nullptr;

Clock::time_point after(double seconds) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

// Waits for `events` on fd until `deadline`, waking every slice to ask `stop`. True when ready.
template <class Stop>
bool wait_for(int fd, short events, Clock::time_point deadline, const Stop& stop) {
  while (!stop()) {
    const auto remaining = deadline - Clock::now();
    if (remaining <= Clock::duration::zero()) return false;  // so a false return past the deadline is its timeout
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(remaining).count();
    pollfd p{fd, events, 0};
    const int r = ::poll(&p, 1, static_cast<int>(left < kSliceMs ? left : kSliceMs));
    if (r > 0) return true;  // ready, hung up or in error: the read or write says which
    if (r < 0 && errno != EINTR) return false;
  }
  return false;
}

void peer_or_local(int fd, bool peer, std::string& ip, int& port) {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  const int r = peer ? ::getpeername(fd, reinterpret_cast<sockaddr*>(&addr), &len)
                     : ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  if (r != 0) return;
  char host[NI_MAXHOST], serv[NI_MAXSERV];
  if (::getnameinfo(reinterpret_cast<sockaddr*>(&addr), len, host, sizeof host, serv, sizeof serv,
                    NI_NUMERICHOST | NI_NUMERICSERV) == 0) {
    ip = host;
    port = std::atoi(serv);
  }
}

// A socket stream whose reads share one deadline per request (set by start_request) and whose
// writes each wait at most write_timeout_s for room.
template <class Stop>
class DeadlineStream : public httplib::Stream {
 public:
  DeadlineStream(int fd, double write_timeout_s, Stop stop) : fd_(fd), write_timeout_s_(write_timeout_s), stop_(stop) {}

  void start_request(Clock::time_point deadline) {
    deadline_ = deadline;
    timed_out_ = false;
  }
  bool timed_out() const { return timed_out_; }
  bool buffered() const { return pos_ < end_; }

  bool is_readable() const override { return buffered() || wait_for(fd_, POLLIN, deadline_, stop_); }
  bool is_writable() const override { return wait_for(fd_, POLLOUT, after(write_timeout_s_), stop_); }

  ssize_t read(char* ptr, size_t size) override {
    if (!buffered()) {
      if (!wait_for(fd_, POLLIN, deadline_, stop_)) {
        timed_out_ = Clock::now() >= deadline_;
        if (timed_out_ && tl_request) tl_request->timed_out = true;
        return -1;
      }
      const ssize_t n = ::recv(fd_, buffer_, sizeof buffer_, 0);
      if (n <= 0) return n;
      pos_ = 0;
      end_ = static_cast<std::size_t>(n);
    }
    const std::size_t n = std::min(size, end_ - pos_);
    std::memcpy(ptr, buffer_ + pos_, n);
    pos_ += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, size_t size) override {
    for (;;) {
      if (!is_writable()) return -1;
      const ssize_t n = ::send(fd_, ptr, size, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n >= 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) return n;
    }
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override { peer_or_local(fd_, true, ip, port); }
  void get_local_ip_and_port(std::string& ip, int& port) const override { peer_or_local(fd_, false, ip, port); }
  socket_t socket() const override { return fd_; }

 private:
  int fd_;
  double write_timeout_s_;
  Stop stop_;
  Clock::time_point deadline_ = Clock::now();
  bool timed_out_ = false;
  char buffer_[4096];
  std::size_t pos_ = 0, end_ = 0;
};

}  // namespace

// The task queue: a worker per connection being served, up to max_connections (started as
// needed, kept), and one thread that answers the connections beyond with 503.
class GuardedServer::Pool : public httplib::TaskQueue {
 public:
  Pool(std::size_t max_connections, std::atomic<int>& active, std::atomic<int>& peak)
      : max_(max_connections), active_(active), peak_(peak), refuser_([this] { refuse_loop(); }) {}

  void enqueue(std::function<void()> fn) override {
    std::unique_lock lock(mutex_);
    if (serving_ >= max_) {
      if (refusing_.size() < kMaxRefusing) {
        refusing_.push_back(std::move(fn));
        cv_.notify_all();
        return;
      }
      lock.unlock();
      tl_mode = Mode::Drop;  // flooded: close at once, on the accepting thread
      fn();
      return;
    }
    ++serving_;
    tasks_.push_back(std::move(fn));
    if (tasks_.size() > idle_) {  // every queued connection has an idle worker to take it
      ++idle_;
      workers_.emplace_back([this] { work_loop(); });
    }
    cv_.notify_all();
  }

  void shutdown() override {
    {
      std::lock_guard lock(mutex_);
      shutdown_ = true;
    }
    cv_.notify_all();
    for (std::thread& t : workers_) t.join();
    refuser_.join();
  }

 private:
  static constexpr std::size_t kMaxRefusing = 256;

  void work_loop() {
    std::unique_lock lock(mutex_);
    for (;;) {
      cv_.wait(lock, [&] { return shutdown_ || !tasks_.empty(); });
      if (tasks_.empty()) return;
      std::function<void()> fn = std::move(tasks_.front());
      tasks_.pop_front();
      --idle_;
      lock.unlock();
      const int now = ++active_;
      for (int p = peak_.load(); now > p && !peak_.compare_exchange_weak(p, now);) {
      }
      tl_mode = Mode::Serve;
      fn();
      --active_;
      lock.lock();
      --serving_;
      ++idle_;
    }
  }

  void refuse_loop() {
    std::unique_lock lock(mutex_);
    for (;;) {
      cv_.wait(lock, [&] { return shutdown_ || !refusing_.empty(); });
      if (refusing_.empty()) return;
      std::function<void()> fn = std::move(refusing_.front());
      refusing_.pop_front();
      lock.unlock();
      tl_mode = Mode::Refuse;
      fn();
      lock.lock();
    }
  }

  const std::size_t max_;
  std::atomic<int>& active_;
  std::atomic<int>& peak_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> tasks_, refusing_;
  std::size_t serving_ = 0, idle_ = 0;
  bool shutdown_ = false;
  std::vector<std::thread> workers_;
  std::thread refuser_;
};

GuardedServer::GuardedServer(const HttpLimits& limits) : limits_(limits) {
  new_task_queue = [this] { return new Pool(static_cast<std::size_t>(limits_.max_connections), active_, peak_); };
  set_keep_alive_max_count(static_cast<std::size_t>(limits.keep_alive_requests));
}

HttpConnectionCounts GuardedServer::counts() const {
  return {accepted_.load(), refused_.load(), timed_out_.load(), active_.load(), peak_.load()};
}

void GuardedServer::close_after_reply() {
  if (tl_request) tl_request->close_after = true;
}

bool GuardedServer::request_timed_out() {
  return tl_request && tl_request->timed_out;
}

void GuardedServer::refuse(socket_t sock) {
  ++refused_;
  static const std::string kBody = R"({"error":"too many connections (http.max_connections); try again"})";
  const std::string reply = "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json\r\nContent-Length: " +
                            std::to_string(kBody.size()) + "\r\nRetry-After: 1\r\nConnection: close\r\n\r\n" + kBody;
  const auto stop = [this] { return stopping(); };
  std::size_t sent = 0;
  while (sent < reply.size() && wait_for(sock, POLLOUT, after(1.0), stop)) {
    const ssize_t n = ::send(sock, reply.data() + sent, reply.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  // Read what the client sent until it closes (briefly), so that closing does not reset the
  // connection before the client has read the reply.
  ::shutdown(sock, SHUT_WR);
  const auto until = after(1.0);
  char sink[4096];
  while (wait_for(sock, POLLIN, until, stop) && ::recv(sock, sink, sizeof sink, 0) > 0) {
  }
}

bool GuardedServer::process_and_close_socket(socket_t sock) {
  if (tl_mode == Mode::Refuse) refuse(sock);
  if (tl_mode != Mode::Serve) {
    if (tl_mode == Mode::Drop) ++refused_;
    ::close(sock);
    return false;
  }
  ++accepted_;
  const auto stop = [this] { return stopping(); };
  DeadlineStream<decltype(stop)> stream(sock, limits_.write_timeout_s, stop);
  bool ok = false;
  // The first request's time counts from the connection; a later one's from its first byte.
  const auto first_deadline = after(limits_.read_timeout_s);
  for (int served = 0; served < limits_.keep_alive_requests; ++served) {
    const auto idle_until = served == 0 ? first_deadline : after(limits_.keep_alive_s);
    if (!stream.buffered() && !wait_for(sock, POLLIN, idle_until, stop)) {
      if (served == 0 && !stopping()) ++timed_out_;  // connected, never sent a byte
      break;
    }
    RequestFlags flags;
    tl_request = &flags;
    stream.start_request(served == 0 ? first_deadline : after(limits_.read_timeout_s));
    bool connection_closed = false;
    const bool close = served + 1 == limits_.keep_alive_requests || stopping();
    ok = process_request(stream, close, connection_closed, [](httplib::Request&) {});
    tl_request = nullptr;
    if (flags.timed_out) ++timed_out_;
    if (!ok || connection_closed || close || flags.close_after || flags.timed_out) break;
  }
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  return ok;
}

}  // namespace omni
