#pragma once
// Test double of the RIC60A kit behind its FT232H, at the level of USB transfers: it takes the
// host's vendor control requests and bulk OUT bytes, answers register reads, runs acquisitions
// and hands out bulk IN packets (512 bytes, two status bytes each) like the chip in synchronous
// FIFO mode. Its firmware follows docs/usb-protocol.md: the reference clock must be
// programmed, the VCO table uploaded and the sweep rate set before it streams, and the bytes
// per sweep come from ITS registers (so a wrong encoding on the host shows as wrong data).
// Glitches (corrupt header, bad length, aborted transfer) are scripted per acquisition/sweep.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "radar_io/usb/protocol.hpp"
#include "radar_io/usb/ric_config.hpp"

namespace omni::test {

enum class Glitch { CorruptToken, BadLength, Abort };

// The synthetic echo every sweep carries: one target, 1-bit quantised with seeded noise.
struct SynthTone {
  double range_m = 1.2;
  double doa_phase_rad = 0.6;  // Rx2 phase relative to Rx1
  double noise = 0.4;          // std-dev relative to the tone amplitude
  std::uint64_t seed = 7;
};

struct ControlRecord {
  std::uint8_t request_type = 0, request = 0;
  std::uint16_t value = 0, index = 0;
};

class KitModel {
 public:
  explicit KitModel(SynthTone tone = {}) : tone_(tone) {}

  // Scripts a glitch on sweep `sweep` of acquisition `acquisition` (both counted from 0).
  void add_glitch(int acquisition, int sweep, Glitch glitch) { glitches_[{acquisition, sweep}] = glitch; }

  // Host -> device.
  void control(std::uint8_t request_type, std::uint8_t request, std::uint16_t value, std::uint16_t index);
  void bulk_out(const std::uint8_t* data, std::size_t size);
  // Device -> host: the bytes of one bulk IN transfer of at most `capacity` bytes, or
  // std::nullopt while the transfer stays pending (no data and the latency timer not expired).
  std::optional<std::vector<std::uint8_t>> bulk_in(std::size_t capacity, bool latency_expired);

  // Power cycle (replug): registers and FIFO back to power-on; records and counters are kept.
  void power_on_reset();

  // Inspection.
  const std::vector<ControlRecord>& controls() const { return controls_; }
  const std::vector<usb::RegisterWrite>& writes() const { return writes_; }
  const std::vector<std::string>& errors() const { return errors_; }  // host protocol violations
  int acquisitions() const { return acquisitions_; }
  int ric_frames() const { return ric_frames_; }
  const usb::RicConfig* ric_config() const { return ric_frames_ > 0 ? &ric_ : nullptr; }
  std::vector<std::uint16_t> vco_table() const { return vco_; }
  double f_acq_hz() const;
  std::size_t sweep_bytes() const;  // B as the firmware computes it from its registers
  // The data bytes of sweep `sweep` of acquisition `acquisition` (generated on demand, seeded).
  std::vector<std::uint8_t> sweep_payload(int acquisition, int sweep) const;
  std::uint32_t control_register() const { return control_; }
  static constexpr std::uint32_t kFirmwareVersion = 0x00030001;

 private:
  void execute_frame(const std::vector<std::uint8_t>& frame);
  void write_register(std::uint32_t address, std::uint32_t value);
  std::uint32_t read_register(std::uint32_t address);
  void reply(std::uint32_t value);
  void start_acquisition(int n_sweeps);
  void error(const std::string& what) { errors_.push_back(what); }

  SynthTone tone_;
  std::map<std::pair<int, int>, Glitch> glitches_;
  std::vector<ControlRecord> controls_;
  std::vector<usb::RegisterWrite> writes_;
  std::vector<std::string> errors_;
  std::vector<std::uint8_t> out_;  // OUT bytes not yet parsed into a frame
  std::deque<std::uint8_t> fifo_;  // IN bytes waiting in the chip
  bool sync_fifo_ = false;

  // Firmware registers.
  std::uint32_t control_ = 0, stream_ = 0, pll_control_ = 0, pll_select_ = 0, sweep_rate_ = 0;
  std::uint32_t vco_enable_ = 0, vco_length_ = 0;
  int pll_busy_polls_ = 0;
  bool pll_locked_ = false, vco_loaded_ = false;
  std::map<std::uint32_t, std::uint32_t> pll_counters_;  // select -> value
  std::vector<std::uint16_t> vco_;
  usb::RicConfig ric_{}, ric_shift_{};
  int spi_byte_ = 0, spi_status_polls_ = 0, ric_frames_ = 0;
  std::uint32_t spi_last_read_ = 0;
  bool spi_frame_ = false;
  int acquisitions_ = 0;
};

}  // namespace omni::test
