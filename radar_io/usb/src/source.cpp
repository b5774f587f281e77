#include "radar_io/usb/source.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "radar_io/usb/echo.hpp"
#include "radar_io/usb/vco.hpp"

namespace omni {
namespace {

constexpr int kStallsBeforeReopen = 3;  // stalled acquisitions in a row before the kit is reopened

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

UsbEchoSource::UsbEchoSource(UsbKitOptions options, const RadarParams& radar, UsbEventLog log, UsbOpener open)
    : options_(std::move(options)), log_(std::move(log)), open_(std::move(open)) {
  if (options_.n_sweeps < 1 || options_.n_sweeps > 50)
    throw std::invalid_argument("radar.usb.n_sweeps: " + std::to_string(options_.n_sweeps) + " outside 1 .. 50");
  if (options_.vco_enable_mask < 1 || options_.vco_enable_mask > 3)
    throw std::invalid_argument("radar.usb.vco_enable_mask: must be 1, 2 or 3");
  if (!(options_.timeout_s > 0) || !(options_.reset_hold_s >= 0) || !(options_.reconnect_min_s > 0) ||
      options_.reconnect_max_s < options_.reconnect_min_s)
    throw std::invalid_argument("radar.usb: timeouts must be > 0 and reconnect_min_s <= reconnect_max_s");
  const double f_acq_hz = usb::PllCounters{}.f_acq_hz();
  if (std::abs(radar.sample_rate_hz - f_acq_hz) > 1e-6 * f_acq_hz)
    throw std::invalid_argument("radar.sample_rate_hz: the kit samples at " + fixed(f_acq_hz, 0) + " Hz, got " +
                                fixed(radar.sample_rate_hz, 0));
  try {
    ric_ = usb::parse_ric_config(options_.ric_config);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("radar.usb.ric_config: ") + e.what());
  }
  ric_text_ = usb::dashed_hex(ric_);
  const auto volts =
      options_.vco_table_file.empty() ? usb::default_vco_triangle_v() : usb::load_vco_table(options_.vco_table_file);
  vco_codes_ = usb::vco_dac_codes(volts);
  t_sweep_s_ = radar.t_sweep_s;
  usb::sweep_rate_word(static_cast<int>(vco_codes_.size()), t_sweep_s_);  // throws for an impossible sweep time
  sweep_bytes_ = usb::sweep_data_bytes(f_acq_hz, t_sweep_s_);
  samples_per_sweep_ = static_cast<int>(std::lround(radar.sample_rate_hz * t_sweep_s_));
  backoff_s_ = options_.reconnect_min_s;
  connect();
}

UsbEchoSource::~UsbEchoSource() {
  if (!kit_) return;
  try {
    kit_->close();
  } catch (const usb::UsbError&) {
    // The kit went away while closing: nothing left to switch off.
  }
}

void UsbEchoSource::connect() {
  const int timeout_ms = static_cast<int>(std::lround(options_.timeout_s * 1e3));
  auto transport = open_(options_.serial, timeout_ms);
  auto kit = std::make_unique<usb::Ric60aKit>(*transport, options_.timeout_s);
  kit->setup_fifo();
  kit->start_up(options_.reset_hold_s);
  const std::uint32_t firmware = kit->firmware_version();
  kit->upload_vco(vco_codes_, static_cast<std::uint32_t>(options_.vco_enable_mask));
  kit->set_sweep_time(t_sweep_s_);
  const std::string readback = kit->configure_ric(ric_);
  {
    std::lock_guard lock(mutex_);
    stats_.firmware_version = firmware;
    stats_.device = transport->describe();
    stats_.ric_readback = readback;
    stats_.connected = true;
  }
  char version[16];
  std::snprintf(version, sizeof version, "0x%X", firmware);
  note("usb: kit " + transport->describe() + " ready: firmware " + version + ", RIC read-back " + readback +
       (readback == usb::hex_digits(ric_) ? "" : " (differs from the configuration " + usb::hex_digits(ric_) + ")"));
  transport_ = std::move(transport);
  kit_ = std::move(kit);
  stalls_in_a_row_ = 0;
}

std::optional<RadarEcho> UsbEchoSource::next_echo() {
  while (!stop_.load()) {
    if (!pending_.empty()) {
      RadarEcho echo = std::move(pending_.front());
      pending_.pop_front();
      std::lock_guard lock(mutex_);
      ++stats_.echoes;
      stats_.sweeps += echo.n_sweeps;
      return echo;
    }
    if (!kit_ && !reconnect()) break;
    try {
      acquire_once();
    } catch (const usb::UsbError& e) {
      lose(e);
    }
  }
  return std::nullopt;
}

void UsbEchoSource::acquire_once() {
  usb::Acquisition acq = kit_->acquire(options_.n_sweeps, sweep_bytes_, &stop_);
  if (acq.interrupted) return;  // stopping: an acquisition cut short is no glitch
  {
    std::lock_guard lock(mutex_);
    ++stats_.acquisitions;
    stats_.corrupt_headers += acq.frames.corrupt_headers;
    stats_.resyncs += acq.frames.resyncs;
    stats_.lost_sweeps += acq.frames.lost_sweeps;
    stats_.malformed_packets += acq.malformed_packets;
    if (acq.timed_out) ++stats_.timeouts;
  }
  if (acq.frames.corrupt_headers > 0)
    note("usb: " + std::to_string(acq.frames.corrupt_headers) + " corrupt sweep header(s), " +
         std::to_string(acq.frames.lost_sweeps) + " sweep(s) lost, resynchronised");
  const usb::EchoRunInfo info{acq.start_stamp_s, t_sweep_s_, samples_per_sweep_, ric_text_};
  for (RadarEcho& e : usb::echoes_from_sweeps(acq.sweeps, info)) pending_.push_back(std::move(e));
  if (!acq.timed_out) {
    stalls_in_a_row_ = 0;
    return;
  }
  note("usb: the kit stopped sending (aborted transfer); stream restarted");
  if (++stalls_in_a_row_ >= kStallsBeforeReopen)
    throw usb::UsbError(usb::UsbFailure::Timeout, "usb: the kit stalled " + std::to_string(stalls_in_a_row_) +
                                                      " acquisitions in a row; reopening it");
}

void UsbEchoSource::lose(const usb::UsbError& error) {
  if (error.failure() != usb::UsbFailure::Disconnected) {
    try {
      kit_->close();
    } catch (const usb::UsbError&) {
      // Closing a misbehaving kit may fail as well; it is reopened from scratch anyway.
    }
  }
  kit_.reset();
  transport_.reset();
  backoff_s_ = options_.reconnect_min_s;
  {
    std::lock_guard lock(mutex_);
    ++stats_.disconnects;
    stats_.connected = false;
    stats_.last_error = error.what();
  }
  note(std::string(error.what()) + " (" + usb::failure_name(error.failure()) + "); reconnecting");
}

bool UsbEchoSource::reconnect() {
  while (wait(backoff_s_)) {
    try {
      connect();
      std::lock_guard lock(mutex_);
      ++stats_.reconnects;
      return true;
    } catch (const usb::UsbError& e) {
      {
        std::lock_guard lock(mutex_);
        ++stats_.failed_opens;
        stats_.last_error = e.what();
      }
      backoff_s_ = std::min(2.0 * backoff_s_, options_.reconnect_max_s);
      note(std::string(e.what()) + "; next attempt in " + fixed(backoff_s_, 1) + " s");
    }
  }
  return false;
}

bool UsbEchoSource::wait(double seconds) {
  std::unique_lock lock(mutex_);
  wake_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return stop_.load(); });
  return !stop_.load();
}

void UsbEchoSource::request_stop() {
  {
    std::lock_guard lock(mutex_);
    stop_.store(true);
  }
  wake_.notify_all();
}

UsbSourceStats UsbEchoSource::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

LinkStatus UsbEchoSource::link_status() const {
  const UsbSourceStats s = stats();
  LinkStatus l;
  l.connected = s.connected;
  l.packets = s.echoes;
  l.rejected = s.corrupt_headers + s.malformed_packets;
  l.disconnects = s.disconnects;
  l.reconnects = s.reconnects;
  l.counters = {{"usb_sweeps", s.sweeps},
                {"usb_acquisitions", s.acquisitions},
                {"usb_corrupt_headers", s.corrupt_headers},
                {"usb_resyncs", s.resyncs},
                {"usb_lost_sweeps", s.lost_sweeps},
                {"usb_timeouts", s.timeouts},
                {"usb_malformed_packets", s.malformed_packets},
                {"usb_failed_opens", s.failed_opens},
                {"usb_firmware_version", static_cast<long>(s.firmware_version)}};
  l.last_error = s.last_error;
  return l;
}

std::string UsbEchoSource::describe() const {
  return options_.serial.empty() ? "usb" : "usb:" + options_.serial;
}

void UsbEchoSource::note(const std::string& line) {
  if (log_) log_(line);
}

}  // namespace omni
