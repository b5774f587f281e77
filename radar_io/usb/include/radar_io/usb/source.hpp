#pragma once
// The `usb[:SERIAL]` source: the RIC60A kit as a stream of pose-less RadarEcho messages
// (docs/data-formats.md#radarecho-message), an EchoFeed (radar_io/core/sweep_feed.hpp). It opens and configures the
// kit, runs acquisitions back to back, resynchronises after glitches and reconnects with backoff after a cable pull.
// Poses are not its business: RadarEcho.stamp_s is the host clock (system_clock, seconds since the Unix epoch) when the
// acquisition was started, as the thesis's node stamped it; EchoSweepFeed decodes the messages and PosedSource attaches
// interpolated poses.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "radar_io/core/radar_echo.hpp"
#include "radar_io/core/sweep_feed.hpp"
#include "radar_io/core/types.hpp"
#include "radar_io/usb/kit.hpp"
#include "radar_io/usb/options.hpp"
#include "radar_io/usb/transport.hpp"

namespace omni {

struct UsbSourceStats {
  bool connected = false;  // the kit is open and configured
  long echoes = 0;         // messages delivered by next_echo()
  long sweeps = 0;         // sweeps in those messages
  long acquisitions = 0;
  long corrupt_headers = 0;    // sweep headers without the token or with a bad length
  long resyncs = 0;            // headers found again after a corrupt one
  long lost_sweeps = 0;        // sweeps requested but never delivered
  long timeouts = 0;           // acquisitions that stalled (aborted transfer)
  long malformed_packets = 0;  // bulk packets too short for their status bytes
  long disconnects = 0;        // the kit was lost while running (cable pull, I/O error, stalls)
  long reconnects = 0;         // the kit was opened again after a loss
  long failed_opens = 0;       // reconnection attempts that failed
  std::uint32_t firmware_version = 0;
  std::string device;        // "bus 1 address 2 serial RDK00042"
  std::string ric_readback;  // 38 hex digits the kit read back when last configured
  std::string last_error;    // the last failure, as a sentence for the user
};

// Receives one line per notable event (configured, glitch, lost, reconnecting). Must not throw.
using UsbEventLog = std::function<void(const std::string&)>;
// Opens the kit's USB device (the libusb layer by default).
using UsbOpener = std::function<std::unique_ptr<usb::UsbTransport>(const std::string& serial, int timeout_ms)>;

class UsbEchoSource : public EchoFeed {
 public:
  // Validates the options (throws std::invalid_argument naming the key, usb::VcoTableError for
  // a bad VCO file), then opens and configures the kit: throws usb::UsbError saying why it
  // cannot be used (not found, busy, no permission with the udev rule, ...).
  // radar.sample_rate_hz must be the kit's acquisition clock (25 MHz).
  UsbEchoSource(UsbKitOptions options, const RadarParams& radar, UsbEventLog log = {},
                UsbOpener open = usb::open_kit_libusb);
  // Stops the stream and turns the LED off when the kit is still there.
  ~UsbEchoSource() override;
  UsbEchoSource(const UsbEchoSource&) = delete;
  UsbEchoSource& operator=(const UsbEchoSource&) = delete;

  // The next message; blocks while acquiring, resynchronising or reconnecting. A glitch inside
  // an acquisition of n sweeps yields one message per run of consecutive sweeps. Returns
  // std::nullopt once request_stop() was called.
  std::optional<RadarEcho> next_echo() override;
  // Makes next_echo() return std::nullopt soon: a running acquisition is cut short after the
  // bulk read in progress (at most 0.1 s), a reconnection wait ends at once. Thread-safe.
  void request_stop() override;
  // A snapshot of the counters. Thread-safe.
  UsbSourceStats stats() const;
  // The counters as a live link reports them: packets = messages, rejected = corrupt sweep
  // headers and malformed packets; the rest under counters ("usb_resyncs", ...). Thread-safe.
  LinkStatus link_status() const override;
  // "usb:RDK00042" ("usb" when no serial was asked for).
  std::string describe() const override;
  // Sweep time, sweeps per acquisition and samples per sweep the messages carry.
  double t_sweep_s() const { return t_sweep_s_; }
  int samples_per_sweep() const { return samples_per_sweep_; }

 private:
  void connect();
  void acquire_once();
  void lose(const usb::UsbError& error);
  bool reconnect();
  bool wait(double seconds);
  void note(const std::string& line);

  UsbKitOptions options_;
  UsbEventLog log_;
  UsbOpener open_;
  usb::RicConfig ric_{};
  std::string ric_text_;
  std::vector<std::uint16_t> vco_codes_;
  double t_sweep_s_ = 0.0;
  std::size_t sweep_bytes_ = 0;
  int samples_per_sweep_ = 0;

  std::unique_ptr<usb::UsbTransport> transport_;
  std::unique_ptr<usb::Ric60aKit> kit_;
  int stalls_in_a_row_ = 0;
  double backoff_s_ = 0.0;
  std::deque<RadarEcho> pending_;

  mutable std::mutex mutex_;  // guards stats_ and stop_ waits
  std::condition_variable wake_;
  std::atomic<bool> stop_{false};
  UsbSourceStats stats_;
};

}  // namespace omni
