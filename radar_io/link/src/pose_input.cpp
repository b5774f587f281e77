#include "radar_io/link/pose_input.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <vector>

#include "radar_io/pose/lines.hpp"

namespace omni {
namespace {

constexpr double kPollS = 0.1;        // the reader checks for stop this often
constexpr double kBackoffMinS = 0.1;  // first wait before reconnecting; doubles per failure
constexpr double kBackoffMaxS = 2.0;
constexpr std::size_t kMaxLineBytes = 4096;

}  // namespace

PoseInput::PoseInput(const std::string& uri, PoseStream& stream) : uri_(uri), stream_(stream) {
  const auto colon = uri.find(':');
  const std::string scheme = uri.substr(0, colon);
  if (colon == std::string::npos || (scheme != "tcp" && scheme != "udp"))
    throw std::invalid_argument("pose input '" + uri + "': expected tcp:HOST:PORT or udp:HOST:PORT");
  try {
    endpoint_ = net::parse_endpoint(uri.substr(colon + 1));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("pose input '" + uri + "': " + e.what());
  }
  udp_ = scheme == "udp";
  if (udp_) {
    udp_socket_ = net::bind_udp(endpoint_);
    udp_port_ = net::local_port(udp_socket_);
    status_.connected = true;
    thread_ = std::thread([this] { run_udp(); });
  } else {
    thread_ = std::thread([this] { run_tcp(); });
  }
}

PoseInput::~PoseInput() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  stream_.close();
}

bool PoseInput::pause(double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!stop_ && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return !stop_;
}

void PoseInput::take_line(const std::string& line) {
  const PoseLineResult r = parse_pose_line(line);
  std::lock_guard lock(mutex_);
  if (r.pose) {
    ++status_.packets;
    stream_.add(*r.pose);
  } else if (!r.error.empty()) {
    ++status_.rejected;
    status_.last_error = "pose line rejected: " + r.error;
  }
}

void PoseInput::take_bytes(const char* data, std::size_t n, bool whole_datagram) {
  partial_.append(data, n);
  std::size_t start = 0;
  for (std::size_t nl; (nl = partial_.find('\n', start)) != std::string::npos; start = nl + 1)
    take_line(partial_.substr(start, nl - start));
  partial_.erase(0, start);
  if (whole_datagram || partial_.size() > kMaxLineBytes) {  // a datagram ends its last line
    if (!partial_.empty()) take_line(partial_);
    partial_.clear();
  }
}

void PoseInput::run_tcp() {
  double backoff_s = kBackoffMinS;
  bool was_connected = false;
  std::vector<std::uint8_t> buffer(64 * 1024);
  while (!stop_) {
    std::string error;
    net::Socket s = net::connect_tcp(endpoint_, 1.0, error);
    if (!s.valid()) {
      {
        std::lock_guard lock(mutex_);
        status_.last_error = "pose input " + uri_ + ": " + error;
      }
      if (!pause(backoff_s)) break;
      backoff_s = std::min(backoff_s * 2.0, kBackoffMaxS);
      continue;
    }
    {
      std::lock_guard lock(mutex_);
      status_.connected = true;
      if (was_connected) ++status_.reconnects;
    }
    was_connected = true;
    backoff_s = kBackoffMinS;
    partial_.clear();
    while (!stop_) {
      std::size_t n = 0;
      const net::IoStatus st = net::receive_some(s, buffer, kPollS, n, error);
      if (st == net::IoStatus::Timeout) continue;
      if (st != net::IoStatus::Data) break;
      take_bytes(reinterpret_cast<const char*>(buffer.data()), n, false);
    }
    std::lock_guard lock(mutex_);
    status_.connected = false;
    if (!stop_) {
      ++status_.disconnects;
      status_.last_error = "pose input " + uri_ + ": connection lost" + (error.empty() ? "" : " (" + error + ")");
    }
  }
}

void PoseInput::run_udp() {
  std::vector<std::uint8_t> buffer(64 * 1024);
  while (!stop_) {
    std::size_t n = 0;
    std::string error;
    const net::IoStatus st = net::receive_some(udp_socket_, buffer, kPollS, n, error);
    if (st == net::IoStatus::Data) {
      take_bytes(reinterpret_cast<const char*>(buffer.data()), n, true);
    } else if (st == net::IoStatus::Error) {
      std::lock_guard lock(mutex_);
      status_.last_error = "pose input " + uri_ + ": " + error;
    }
  }
}

LinkStatus PoseInput::link_status() const {
  LinkStatus s;
  {
    std::lock_guard lock(mutex_);
    s = status_;
  }
  const PoseStreamStats p = stream_.stats();
  s.counters["pose_lines"] = s.packets;
  s.counters["pose_lines_rejected"] = s.rejected;
  s.counters["poses_duplicate"] = p.duplicates;
  s.counters["poses_out_of_order"] = p.out_of_order;
  s.counters["poses_wrong_frame"] = p.wrong_frame;
  return s;
}

}  // namespace omni
