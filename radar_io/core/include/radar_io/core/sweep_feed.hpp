#pragma once
// Pose-less radar input, for sources whose poses come from elsewhere (the USB kit and a pose
// input, radar_io/link/posed_source.hpp): sweeps stamped on the host clock, or whole RadarEcho messages that a
// raw decoder splits into sweeps.

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "radar_io/core/live_source.hpp"
#include "radar_io/core/radar_echo.hpp"
#include "radar_io/core/record_sink.hpp"
#include "radar_io/core/types.hpp"

namespace omni {

// One sweep without a pose.
struct StampedSweep {
  double stamp_s = 0.0;  // start of the sweep, host clock (seconds)
  int sensor_index = 0;
  RangeProfile profile;
};

// A stream of pose-less sweeps.
class SweepFeed {
 public:
  virtual ~SweepFeed() = default;
  // The next sweep; blocks while waiting for the device. std::nullopt at the end of the stream or
  // once request_stop() was called.
  virtual std::optional<StampedSweep> next() = 0;
  // Makes next() return std::nullopt soon. Thread-safe.
  virtual void request_stop() = 0;
  // e.g. "usb:RDK00042".
  virtual std::string describe() const = 0;
  // The feed's counters. Thread-safe.
  virtual LinkStatus link_status() const { return {}; }
  // Hands every radar message, as received, to `sink` (nullptr: stop; --record). False when the
  // feed has no raw messages (then nothing is recorded). Call before the first next().
  virtual bool attach_recorder(RecordSink* sink) {
    (void)sink;
    return false;
  }
};

// A stream of pose-less RadarEcho messages (the USB kit's UsbEchoSource has this shape).
class EchoFeed {
 public:
  virtual ~EchoFeed() = default;
  // The next message; blocks while acquiring. std::nullopt at the end or after request_stop().
  virtual std::optional<RadarEcho> next_echo() = 0;
  // Makes next_echo() return std::nullopt soon. Thread-safe.
  virtual void request_stop() = 0;
  virtual std::string describe() const = 0;
  // The feed's counters. Thread-safe.
  virtual LinkStatus link_status() const { return {}; }
};

// Turns one RadarEcho into its sweeps (sweep j stamped echo.stamp_s + j * t_sweep_s), appending
// them to `sweeps`. Returns false with `error` set for a message the decoder rejects.
using EchoToSweeps = std::function<bool(const RadarEcho& echo, std::vector<StampedSweep>& sweeps, std::string& error)>;

// A SweepFeed over an EchoFeed and a raw decoder. Rejected messages are counted
// ("echoes_rejected") and skipped.
class EchoSweepFeed : public SweepFeed {
 public:
  // Throws std::invalid_argument if `echoes` or `to_sweeps` is empty.
  EchoSweepFeed(std::unique_ptr<EchoFeed> echoes, EchoToSweeps to_sweeps);

  std::optional<StampedSweep> next() override;
  void request_stop() override { echoes_->request_stop(); }
  std::string describe() const override { return echoes_->describe(); }
  LinkStatus link_status() const override;
  bool attach_recorder(RecordSink* sink) override {
    record_ = sink;
    return true;
  }

 private:
  RecordSink* record_ = nullptr;
  std::unique_ptr<EchoFeed> echoes_;
  EchoToSweeps to_sweeps_;
  std::vector<StampedSweep> pending_;  // sweeps of the current message, in reverse order
  mutable std::mutex mutex_;           // guards the counters below
  long echoes_rejected_ = 0;
  std::string last_error_;
};

}  // namespace omni
