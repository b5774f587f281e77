#pragma once
// The sending end of a radar link (radar_emulator): streams a Source's frames over TCP in the
// wire format of radar_io/link/wire.hpp, each as a pose packet followed by its sweep packet (same stamp),
// paced at the stamps times a speed factor, and an end-of-stream packet after the last frame.
// One client at a time; when a client goes, the stream waits for the next and resumes with the
// frame that was being sent.

#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "radar_io/core/source.hpp"
#include "radar_io/core/types.hpp"
#include "radar_io/link/socket.hpp"

namespace omni {

struct StreamerOptions {
  double speed = 1.0;             // 1 = real time, 4 = four times faster; 0 = as fast as the link takes
  std::string frame_id = "odom";  // parent frame named in the pose packets
  double send_timeout_s = 5.0;    // a client that takes nothing for this long is dropped
};

struct StreamerStats {
  long frames = 0;        // frames sent completely
  long packets = 0;       // packets sent completely
  long clients = 0;       // connections accepted
  long lost_clients = 0;  // connections that went before the end of the stream
};

class TcpStreamer {
 public:
  // Serves on `listener` (listen_tcp). Throws std::invalid_argument for a negative speed.
  TcpStreamer(net::Socket listener, Source& source, StreamerOptions options);

  // Streams the whole source (returns after the end-of-stream packet went to a client) or until
  // *stop. `log` receives one line per client event (may be empty). Exceptions from the source
  // propagate.
  void run(const std::atomic<bool>* stop, const std::function<void(const std::string&)>& log = {});

  const StreamerStats& stats() const { return stats_; }

 private:
  bool wait_for_client(const std::atomic<bool>* stop, const std::function<void(const std::string&)>& log);
  bool send_frame(const Frame& frame, const std::function<void(const std::string&)>& log);
  bool send_packet(const std::vector<std::uint8_t>& bytes, const std::function<void(const std::string&)>& log);

  net::Socket listener_;
  net::Socket client_;
  Source& source_;
  StreamerOptions options_;
  std::uint32_t sequence_ = 0;
  StreamerStats stats_;
};

}  // namespace omni
