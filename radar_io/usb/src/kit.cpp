#include "radar_io/usb/kit.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "radar_io/usb/vco.hpp"

namespace omni::usb {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kPulseMs = 50;      // acquisition-clock reset pulse and bit-mode settle time
constexpr int kPollReadMs = 100;  // one bulk read while waiting for data
constexpr int kDrainReadMs = 20;  // one bulk read while draining
constexpr int kMaxDrainReads = 200;

void sleep_ms(double ms) {
  if (ms > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(ms));
}

double wall_clock_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%X", v);
  return buf;
}

}  // namespace

Ric60aKit::Ric60aKit(UsbTransport& usb, double timeout_s) : usb_(usb), timeout_s_(timeout_s), raw_(kTransferBytes) {
  if (!(timeout_s > 0)) throw std::invalid_argument("Ric60aKit: timeout must be > 0");
}

void Ric60aKit::setup_fifo() {
  for (const FtdiRequest& r : ftdi_open_sequence()) {
    usb_.control_out(r.request, r.value, r.index);
    sleep_ms(r.wait_after_ms);
  }
  rx_.clear();
}

void Ric60aKit::write_register(std::uint32_t address, std::uint32_t value) {
  usb_.bulk_write(encode_register_write(address, value));
}

void Ric60aKit::write_registers(std::span<const RegisterWrite> writes) {
  constexpr std::size_t kPerTransfer = kTransferBytes / sizeof(WriteFrame);
  std::vector<std::uint8_t> bytes;
  for (std::size_t at = 0; at < writes.size(); at += kPerTransfer) {
    bytes.clear();
    for (std::size_t i = at; i < std::min(writes.size(), at + kPerTransfer); ++i) {
      const WriteFrame f = encode_register_write(writes[i].address, writes[i].value);
      bytes.insert(bytes.end(), f.begin(), f.end());
    }
    usb_.bulk_write(bytes);
  }
}

std::uint32_t Ric60aKit::read_register(std::uint32_t address) {
  usb_.bulk_write(encode_register_read(address));
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s_);
  while (rx_.size() < kReplyBytes) {
    if (Clock::now() > deadline)
      throw UsbError(UsbFailure::Timeout,
                     "usb: no reply to the read of register " + hex(address) + " from " + usb_.describe());
    read_fifo(rx_, kPollReadMs);
  }
  const auto value = parse_register_reply(std::span(rx_).first(kReplyBytes));
  if (!value)
    throw UsbError(UsbFailure::Protocol, "usb: the reply to the read of register " + hex(address) +
                                             " does not start with 00 00 00 FF (got " + hex(load_le32(rx_, 0)) + ")");
  rx_.erase(rx_.begin(), rx_.begin() + kReplyBytes);
  return *value;
}

std::size_t Ric60aKit::read_fifo(std::vector<std::uint8_t>& out, int timeout_ms, int* malformed) {
  const std::size_t n = usb_.bulk_read(raw_, timeout_ms);
  const std::size_t before = out.size();
  const int bad = strip_ftdi_status(std::span(raw_).first(n), out, kPacketBytes);
  if (malformed) *malformed += bad;
  return out.size() - before;
}

void Ric60aKit::set_control(std::uint32_t value) {
  control_ = value;
  write_register(kRegControl, control_);
}

void Ric60aKit::pulse_acq_clock_reset() {
  set_control(control_ | kCtrlAcqClockReset);
  sleep_ms(kPulseMs);
  set_control(control_ & ~kCtrlAcqClockReset);
}

void Ric60aKit::poll_until(std::uint32_t address, std::uint32_t mask, bool set, const char* what) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s_);
  while (((read_register(address) & mask) != 0) != set)
    if (Clock::now() > deadline) throw UsbError(UsbFailure::Timeout, std::string("usb: timeout waiting for ") + what);
}

void Ric60aKit::program_reference_clock() {
  write_register(kRegPllControl, 1);
  read_register(kRegPllControl);
  write_registers(pll_counter_writes(PllCounters{}));
  write_register(kRegPllControl, 2);
  poll_until(kRegPllControl, 1u, false, "the reference clock (PLL) to lock");
  pulse_acq_clock_reset();
}

void Ric60aKit::start_up(double reset_hold_s) {
  set_control(kCtrlModuleEnable | kCtrlRadarReset);
  set_control(control_ & ~kCtrlRadarReset);
  sleep_ms(reset_hold_s * 1e3);
  set_control(control_ | kCtrlRadarReset);
  program_reference_clock();
  set_control(control_ | kCtrlRicBit2);
  pulse_acq_clock_reset();
  set_control(control_ | kCtrlLed);
}

std::uint32_t Ric60aKit::firmware_version() {
  return read_register(kRegFirmware);
}

void Ric60aKit::upload_vco(std::span<const std::uint16_t> dac_codes, std::uint32_t enable_mask) {
  write_registers(vco_upload_writes(dac_codes, enable_mask));
  vco_samples_ = static_cast<int>(dac_codes.size());
}

void Ric60aKit::set_sweep_time(double t_sweep_s) {
  if (vco_samples_ == 0) throw std::logic_error("Ric60aKit: upload the VCO table before setting the sweep time");
  write_register(kRegSweepRate, sweep_rate_word(vco_samples_, t_sweep_s));
}

std::string Ric60aKit::send_ric_frame(const RicConfig& config) {
  RicConfig readback{};
  write_register(kRegSpi + kSpiFrame, kSpiFrameOn);
  for (std::size_t i = 0; i < config.size(); ++i) {
    read_register(kRegSpi + kSpiStatus);
    write_register(kRegSpi + kSpiWrite, config[i]);
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s_);
    while (true) {
      const std::uint32_t status = read_register(kRegSpi + kSpiStatus);
      if (status & kSpiDone) break;
      if ((status & kSpiError) || Clock::now() > deadline) {
        write_register(kRegSpi + kSpiWrite, 0);
        write_register(kRegSpi + kSpiFrame, 0);
        throw UsbError(UsbFailure::Protocol, "usb: the RIC configuration byte " + std::to_string(i) +
                                                 ((status & kSpiError) ? " failed (SPI error bit)" : " timed out"));
      }
    }
    readback[i] = static_cast<std::uint8_t>(read_register(kRegSpi + kSpiRead));
  }
  write_register(kRegSpi + kSpiEnd, 1);
  write_register(kRegSpi + kSpiFrame, kSpiFrameOn);
  write_register(kRegSpi + kSpiFrame, 0);
  return hex_digits(readback);
}

std::string Ric60aKit::configure_ric(const RicConfig& config) {
  if ((config[0] & 0x80) == 0) {
    set_control((config[0] & 0x04) ? control_ | kCtrlRicBit2 : control_ & ~kCtrlRicBit2);
    pulse_acq_clock_reset();
  }
  send_ric_frame(config);
  return send_ric_frame(config);
}

void Ric60aKit::purge_rx() {
  usb_.control_out(kFtdiReset, kFtdiPurgeRx, kFtdiIndex);
  rx_.clear();
}

Acquisition Ric60aKit::acquire(int n_sweeps, std::size_t sweep_bytes, const std::atomic<bool>* stop) {
  if (n_sweeps < 1 || n_sweeps > 255) throw std::invalid_argument("Ric60aKit::acquire: n_sweeps outside 1 .. 255");
  SweepAssembler assembler(sweep_bytes, n_sweeps);
  Acquisition acq;
  purge_rx();
  write_register(kRegStream, 1);
  acq.start_stamp_s = wall_clock_s();
  write_register(kRegAcquire, static_cast<std::uint32_t>(n_sweeps) << 8 | 1u);
  const auto limit = std::chrono::duration<double>(timeout_s_);
  auto last_progress = Clock::now();
  std::vector<std::uint8_t> fifo;
  while (!assembler.complete()) {
    fifo.clear();
    read_fifo(fifo, kPollReadMs, &acq.malformed_packets);
    const long before = assembler.stats().sweeps;
    assembler.feed(fifo);
    auto done = assembler.take();
    for (auto& s : done) acq.sweeps.push_back(std::move(s));
    if (assembler.stats().sweeps != before) last_progress = Clock::now();
    if (!assembler.complete() && stop && stop->load()) {
      assembler.abort();
      acq.interrupted = true;
    } else if (!assembler.complete() && Clock::now() - last_progress > limit) {
      assembler.abort();
      acq.timed_out = true;
    }
  }
  acq.frames = assembler.stats();
  acq.trailing_bytes = assembler.trailing_bytes();
  if (acq.timed_out || acq.interrupted) stop_stream();
  return acq;
}

std::size_t Ric60aKit::drain() {
  std::size_t drained = 0;
  std::vector<std::uint8_t> sink;
  for (int i = 0; i < kMaxDrainReads; ++i) {
    sink.clear();
    const std::size_t n = read_fifo(sink, kDrainReadMs);
    drained += n;
    if (n == 0) break;
  }
  return drained;
}

void Ric60aKit::stop_stream() {
  write_register(kRegStream, 0);
  drain();
  purge_rx();
}

void Ric60aKit::close() {
  write_register(kRegStream, 0);
  drain();
  write_register(kRegStream, 0);
  set_control(control_ & ~kCtrlLed);
  set_control(control_ & ~kCtrlModuleEnable);
  rx_.clear();
}

}  // namespace omni::usb
