#pragma once
// The `tcp:HOST:PORT` source: connects to a radar link (radar_emulator, or a bridge speaking the
// wire format of radar_io/link/wire.hpp) and turns its sweep, echo and pose packets into frames. Poses come
// on the same link; each sweep gets the pose interpolated at its stamp (radar_io/pose/stream.hpp). Corrupt
// packets are counted and skipped; a lost connection (closed, or silent for idle_timeout_s) is
// retried with backoff; an end-of-stream packet ends the source.

#include <atomic>
#include <chrono>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "radar_io/core/live_source.hpp"
#include "radar_io/core/record_sink.hpp"
#include "radar_io/core/sweep_feed.hpp"
#include "radar_io/link/socket.hpp"
#include "radar_io/link/wire_decoder.hpp"
#include "radar_io/pose/stream.hpp"

namespace omni {

struct TcpSourceOptions {
  PoseMatchOptions pose_match;
  double connect_timeout_s = 2.0;
  double reconnect_min_s = 0.1;           // first wait after a failed or lost connection; doubles
  double reconnect_max_s = 2.0;           // longest wait between attempts
  std::size_t max_pending_sweeps = 4096;  // sweeps waiting for a pose; the oldest go beyond
  // A connected link silent this long is taken as lost (a half-open peer: gone without closing)
  // and reconnected; 0 = wait forever.
  double idle_timeout_s = 5.0;
};

class TcpSource : public LiveSource {
 public:
  // `to_sweeps` decodes raw echo packets; without it, echo packets are counted as rejected
  // ("echo packets need the raw decoder"). Does not connect yet (next() does).
  TcpSource(net::Endpoint endpoint, TcpSourceOptions options, EchoToSweeps to_sweeps = {});

  // The next frame; blocks while connecting and reading. std::nullopt after an end-of-stream
  // packet (once every sweep before it is out) or after interrupt().
  std::optional<Frame> next() override;
  double data_seconds() const override;
  std::string describe() const override { return "tcp:" + endpoint_.str(); }
  void interrupt() override { stop_ = true; }
  // Decoder counts ("reject: REASON" per reason, "skipped_bytes", "sequence_gaps"), pose
  // stream counts and the sweeps dropped for want of a pose.
  // Records the link's echo packets and its odometry poses as received. Range-profile sweep
  // packets cannot go into a bag: they are counted as "sweeps_not_recorded".
  bool attach_recorder(RecordSink* sink) override {
    record_ = sink;
    return true;
  }
  LinkStatus link_status() const override;

 private:
  struct Pending {
    StampedSweep sweep;
    std::chrono::steady_clock::time_point arrived;
  };
  bool connect();
  void read_some();
  void take(wire::Packet&& packet);
  void resolve_pending(bool final);
  void drop_pending(long& counter);
  void lose_connection(const std::string& why);
  bool pause(double seconds);

  net::Endpoint endpoint_;
  TcpSourceOptions options_;
  EchoToSweeps to_sweeps_;
  net::Socket socket_;
  wire::StreamDecoder decoder_;
  PoseStream poses_;
  RecordSink* record_ = nullptr;
  long sweeps_not_recorded_ = 0;
  std::deque<Pending> pending_;
  std::deque<Frame> ready_;
  std::vector<std::uint8_t> buffer_;
  std::vector<StampedSweep> echo_sweeps_;
  double backoff_s_;
  std::chrono::steady_clock::time_point last_data_;
  bool ended_ = false;
  bool ever_connected_ = false;
  std::atomic<bool> stop_{false};

  mutable std::mutex mutex_;  // guards status_, the decoder stats copy and the stamps
  LinkStatus status_;
  wire::DecoderStats decoder_stats_;
  long before_first_ = 0, in_gap_ = 0, timed_out_ = 0, overflow_ = 0, echo_rejected_ = 0;
  std::optional<double> first_stamp_s_;
  double last_stamp_s_ = 0.0;
};

}  // namespace omni
