#pragma once
// The RIC60A kit's register protocol over a UsbTransport (docs/usb-protocol.md): the
// FT232H synchronous-FIFO set-up, start-up and reset, reference clock, VCO table, sweep time,
// RIC configuration and acquisitions. Encodings are the pure functions of radar_io/usb/protocol.hpp and
// radar_io/usb/stream.hpp; this class only sequences them. Failures throw UsbError.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "radar_io/usb/protocol.hpp"
#include "radar_io/usb/ric_config.hpp"
#include "radar_io/usb/stream.hpp"
#include "radar_io/usb/transport.hpp"

namespace omni::usb {

// One acquisition as received.
struct Acquisition {
  double start_stamp_s = 0.0;          // host clock (seconds since the Unix epoch) when it was started
  std::vector<AssembledSweep> sweeps;  // complete sweeps in index order (gaps after glitches)
  SweepFrameStats frames;
  bool timed_out = false;     // the stream stopped before every sweep was accounted for
  bool interrupted = false;   // `stop` was raised: the acquisition was cut short
  int malformed_packets = 0;  // bulk packets too short to hold their status bytes
  std::size_t trailing_bytes = 0;
};

class Ric60aKit {
 public:
  // `timeout_s`: a register reply or a sweep not complete within this is a timeout.
  Ric60aKit(UsbTransport& usb, double timeout_s);

  // FTDI set-up: bit mode 0x40FF (sync 245 FIFO), purges, latency 2 ms, RTS/CTS, purges.
  void setup_fifo();
  // Sets module enable and reset-high, holds the radar in reset for `reset_hold_s`, programs
  // the reference clock, sets bit 5, pulses the acquisition-clock reset and turns the LED on.
  void start_up(double reset_hold_s);
  // The firmware version register.
  std::uint32_t firmware_version();
  // Uploads the VCO table (DAC codes) with its enable mask; call before set_sweep_time.
  void upload_vco(std::span<const std::uint16_t> dac_codes, std::uint32_t enable_mask);
  // Sweep rate for the VCO table length of the last upload. Throws std::logic_error before
  // an upload.
  void set_sweep_time(double t_sweep_s);
  // Sends the RIC configuration twice (as the vendor does) and returns the second read-back
  // as 38 hex digits.
  std::string configure_ric(const RicConfig& config);
  // One acquisition of n_sweeps sweeps of sweep_bytes data bytes each: purge RX, stream on,
  // start, then read and frame the sweeps. A glitch (corrupt header) is resynchronised; a
  // stall longer than the timeout ends the acquisition (timed_out) and stops the stream, as
  // does `stop` becoming true (interrupted; checked after every bulk read).
  Acquisition acquire(int n_sweeps, std::size_t sweep_bytes, const std::atomic<bool>* stop = nullptr);
  // After a stall: stream off, drain what is still queued, purge RX.
  void stop_stream();
  // Close: stream off, drain, stream off again, LED off, module disabled.
  void close();

  void write_register(std::uint32_t address, std::uint32_t value);
  // Several writes in as few bulk transfers as possible (the FIFO is a byte stream; RTS/CTS
  // flow control keeps the kit from overrunning).
  void write_registers(std::span<const RegisterWrite> writes);
  // Throws UsbError(Protocol) when the reply is not 00 00 00 FF + value, Timeout when none comes.
  std::uint32_t read_register(std::uint32_t address);

 private:
  void set_control(std::uint32_t value);
  void pulse_acq_clock_reset();
  void program_reference_clock();
  void poll_until(std::uint32_t address, std::uint32_t mask, bool set, const char* what);
  std::string send_ric_frame(const RicConfig& config);
  // One bulk read, status bytes stripped and appended to `out`; returns the data bytes added.
  std::size_t read_fifo(std::vector<std::uint8_t>& out, int timeout_ms, int* malformed = nullptr);
  std::size_t drain();
  void purge_rx();

  UsbTransport& usb_;
  double timeout_s_;
  std::uint32_t control_ = 0;  // shadow of the control register
  int vco_samples_ = 0;
  std::vector<std::uint8_t> raw_;  // one bulk transfer
  std::vector<std::uint8_t> rx_;   // FIFO bytes not yet consumed by a register read
};

}  // namespace omni::usb
