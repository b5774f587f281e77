#pragma once
// The pose input of a pose-less radar (`--poses URI`): a background thread reading pose lines
// (radar_io/pose/lines.hpp) into a PoseStream.
//   tcp:HOST:PORT  connects to a server that writes lines (reconnects with backoff when it goes)
//   udp:HOST:PORT  binds HOST:PORT and takes one or more lines per datagram

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "radar_io/core/live_source.hpp"
#include "radar_io/link/socket.hpp"
#include "radar_io/pose/stream.hpp"

namespace omni {

// Where a pose-less source's poses come from: a background reader filling a PoseStream (the pose
// lines below, or tf with `--poses ros`, octo_server/ros/tf_poses.hpp). Closes the stream when it goes.
class PoseProvider {
 public:
  virtual ~PoseProvider() = default;
  // The reader's counters (names are the provider's). Thread-safe.
  virtual LinkStatus link_status() const = 0;
  // The URI it was opened with (for describe()).
  virtual const std::string& uri() const = 0;
  // The UDP port bound, when it binds one (tests bind port 0); 0 otherwise.
  virtual std::uint16_t udp_port() const { return 0; }
};

class PoseInput : public PoseProvider {
 public:
  // Parses the URI (throws std::invalid_argument naming it for another scheme or a bad
  // endpoint), binds a udp: socket (throws net::SocketError) and starts the reader thread, which
  // adds every accepted line to `stream` (not owned; must outlive this object).
  PoseInput(const std::string& uri, PoseStream& stream);
  // Stops and joins the reader thread, then closes the stream.
  ~PoseInput() override;
  PoseInput(const PoseInput&) = delete;
  PoseInput& operator=(const PoseInput&) = delete;

  // The UDP port bound (the real one for port 0); 0 for tcp:.
  std::uint16_t udp_port() const override { return udp_port_; }
  // Lines read, rejected lines and connection counts (counters "pose_lines",
  // "pose_lines_rejected", plus the stream's "poses_duplicate", "poses_out_of_order",
  // "poses_wrong_frame"). Thread-safe.
  LinkStatus link_status() const override;
  const std::string& uri() const override { return uri_; }

 private:
  void run_tcp();
  void run_udp();
  void take_bytes(const char* data, std::size_t n, bool whole_datagram);
  void take_line(const std::string& line);
  bool pause(double seconds);

  std::string uri_;
  bool udp_ = false;
  net::Endpoint endpoint_;
  net::Socket udp_socket_;
  std::uint16_t udp_port_ = 0;
  PoseStream& stream_;
  std::string partial_;  // an unfinished line (tcp)
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;  // guards status_
  LinkStatus status_;
  std::thread thread_;
};

}  // namespace omni
