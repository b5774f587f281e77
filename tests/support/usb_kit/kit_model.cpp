#include "support/usb_kit/kit_model.hpp"

#include <algorithm>

#include "support/usb_kit/synth_sweep.hpp"

namespace omni::test {
namespace {

using namespace omni::usb;

constexpr std::uint8_t kModemStatus[2] = {0x32, 0x60};  // what an idle FT232H reports
constexpr std::size_t kPacketData = kPacketBytes - kStatusBytes;

void push_le32(std::deque<std::uint8_t>& q, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) q.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

}  // namespace

void KitModel::control(std::uint8_t request_type, std::uint8_t request, std::uint16_t value, std::uint16_t index) {
  controls_.push_back({request_type, request, value, index});
  if (request_type != kFtdiRequestType) return;
  if (index != kFtdiIndex && request != kFtdiSetFlowCtrl)
    error("FTDI request " + std::to_string(request) + " not for interface A");
  if (request == kFtdiSetBitMode) sync_fifo_ = value == kFtdiSyncFifoMode;
  if (request == kFtdiReset && value == kFtdiPurgeRx) fifo_.clear();
}

void KitModel::bulk_out(const std::uint8_t* data, std::size_t size) {
  if (!sync_fifo_) {
    error("bulk OUT before the chip was put into synchronous FIFO mode");
    return;
  }
  out_.insert(out_.end(), data, data + size);
  while (out_.size() >= 8) {
    const std::uint32_t token = load_le32(out_, 0), count = load_le32(out_, 4);
    std::size_t frame = 0;
    if (token == 0xFC000000u && count == 2)
      frame = 16;
    else if (token == 0xFD000000u && count == 1)
      frame = 12;
    if (frame == 0) {
      error("unknown command frame starting " + std::to_string(token));
      out_.clear();
      return;
    }
    if (out_.size() < frame) return;
    execute_frame(std::vector<std::uint8_t>(out_.begin(), out_.begin() + static_cast<std::ptrdiff_t>(frame)));
    out_.erase(out_.begin(), out_.begin() + static_cast<std::ptrdiff_t>(frame));
  }
}

void KitModel::execute_frame(const std::vector<std::uint8_t>& frame) {
  const std::uint32_t address = load_le32(frame, 8);
  if (frame.size() == 16) {
    const std::uint32_t value = load_le32(frame, 12);
    writes_.push_back({address, value});
    write_register(address, value);
  } else {
    reply(read_register(address));
  }
}

void KitModel::reply(std::uint32_t value) {
  push_le32(fifo_, 0xFF000000u);
  push_le32(fifo_, value);
}

double KitModel::f_acq_hz() const {
  if (!pll_locked_) return 0.0;
  const double n = pll_counters_.at(0), m = pll_counters_.at(1), c0 = pll_counters_.at(4);
  return kPllInputHz * m / (n * c0);
}

std::size_t KitModel::sweep_bytes() const {
  if (sweep_rate_ == 0 || f_acq_hz() == 0.0) return 0;
  const double t_sweep_s = static_cast<double>(vco_length_) / sweep_rate_ * 1e-6;
  return sweep_data_bytes(f_acq_hz(), t_sweep_s);
}

void KitModel::write_register(std::uint32_t address, std::uint32_t value) {
  if (address >= kRegVcoTable && address < kRegVcoTable + 4 * 4096) {
    const std::size_t i = (address - kRegVcoTable) / 4;
    if (vco_.size() <= i) vco_.resize(i + 1);
    vco_[i] = static_cast<std::uint16_t>(value);
    return;
  }
  const std::uint32_t spi = address - kRegSpi;
  switch (address) {
    case kRegControl:
      control_ = value;
      return;
    case kRegStream:
      stream_ = value;
      return;
    case kRegSweepRate:
      sweep_rate_ = value;
      return;
    case kRegVcoEnable:
      vco_enable_ = value;
      return;
    case kRegVcoLength:
      vco_length_ = value;
      vco_.clear();
      vco_loaded_ = false;
      return;
    case kRegPllSelect:
      pll_select_ = value;
      return;
    case kRegPllValue:
      if ((pll_select_ & 0x40) && value != 1) error("PLL bypass select with a value other than 1");
      pll_counters_[pll_select_ & 0x0F] = (pll_select_ & 0x40) ? 1u : value;
      return;
    case kRegPllControl:
      pll_control_ = value;
      if (value == 1) pll_locked_ = false;
      if (value == 2) pll_busy_polls_ = 2;
      return;
    case kRegAcquire:
      if (value == kVcoTableDone) {
        vco_loaded_ = vco_.size() == (vco_length_ >> 20) + 1;
        if (!vco_loaded_) error("VCO table length word does not match the samples written");
      } else if ((value & 0xFF) == 1) {
        start_acquisition(static_cast<int>(value >> 8));
      }
      return;
    default:
      break;
  }
  if (spi == kSpiFrame) {
    if (value == kSpiFrameOn && !spi_frame_) {  // a new frame; 0x400 inside the end sequence keeps it
      spi_frame_ = true;
      spi_byte_ = 0;
    } else if (value == 0) {
      spi_frame_ = false;
    }
  } else if (spi == kSpiWrite && spi_frame_ && spi_byte_ < static_cast<int>(kRicConfigBytes)) {
    spi_last_read_ = ric_shift_[static_cast<std::size_t>(spi_byte_)];  // the byte shifted out
    ric_[static_cast<std::size_t>(spi_byte_)] = static_cast<std::uint8_t>(value);
    ++spi_byte_;
    spi_status_polls_ = 1;
  } else if (spi == kSpiEnd) {
    if (spi_byte_ != static_cast<int>(kRicConfigBytes))
      error("RIC frame ended after " + std::to_string(spi_byte_) + " bytes");
    ric_shift_ = ric_;
    ++ric_frames_;
  }
}

std::uint32_t KitModel::read_register(std::uint32_t address) {
  switch (address) {
    case kRegFirmware:
      return kFirmwareVersion;
    case kRegControl:
      return control_;
    case kRegPllControl:
      if (pll_busy_polls_ > 0) {
        if (--pll_busy_polls_ == 0)
          pll_locked_ = pll_counters_.count(0) && pll_counters_.count(1) && pll_counters_.count(4);
        return 3;  // bit 0: still reconfiguring
      }
      return pll_control_ & ~1u;
    case kRegSpi + kSpiStatus:
      if (spi_status_polls_ > 0) {
        --spi_status_polls_;
        return 0;
      }
      return kSpiDone;
    case kRegSpi + kSpiRead:
      return spi_last_read_;
    default:
      return 0;
  }
}

void KitModel::start_acquisition(int n_sweeps) {
  const int a = acquisitions_++;
  if (stream_ != 1 || !pll_locked_ || !vco_loaded_ || sweep_rate_ == 0) {
    error("acquisition started before stream enable, reference clock, VCO table and sweep rate");
    return;
  }
  const std::size_t b = sweep_bytes();
  const std::uint32_t words = static_cast<std::uint32_t>((b + 3) / 4);
  for (int i = 0; i < n_sweeps; ++i) {
    const auto g = glitches_.find({a, i});
    const auto is = [&](Glitch kind) { return g != glitches_.end() && g->second == kind; };
    push_le32(fifo_, is(Glitch::CorruptToken) ? 0x000000C0u : kSweepToken);
    push_le32(fifo_, is(Glitch::BadLength) ? words / 4 : words);
    const std::vector<std::uint8_t> data = sweep_payload(a, i);
    const std::size_t send = is(Glitch::Abort) ? data.size() / 2 : data.size();
    fifo_.insert(fifo_.end(), data.begin(), data.begin() + static_cast<std::ptrdiff_t>(send));
    if (is(Glitch::Abort)) return;  // the firmware gives up mid-sweep
    fifo_.insert(fifo_.end(), 4 * words - b, 0xA5);
  }
}

std::vector<std::uint8_t> KitModel::sweep_payload(int acquisition, int sweep) const {
  return synth_sweep_bytes(sweep_bytes(), f_acq_hz(), tone_, acquisition, sweep);
}

std::optional<std::vector<std::uint8_t>> KitModel::bulk_in(std::size_t capacity, bool latency_expired) {
  if (capacity < kPacketBytes) {
    error("bulk IN transfer smaller than one packet");
    return std::vector<std::uint8_t>{};
  }
  std::vector<std::uint8_t> out;
  while (out.size() + kPacketBytes <= capacity && !fifo_.empty()) {
    const std::size_t n = std::min(kPacketData, fifo_.size());
    out.insert(out.end(), kModemStatus, kModemStatus + 2);
    out.insert(out.end(), fifo_.begin(), fifo_.begin() + static_cast<std::ptrdiff_t>(n));
    fifo_.erase(fifo_.begin(), fifo_.begin() + static_cast<std::ptrdiff_t>(n));
    if (n < kPacketData) return out;  // a short packet ends the transfer
  }
  if (out.size() + kPacketBytes > capacity) return out;  // transfer full
  if (out.empty() && !latency_expired) return std::nullopt;
  out.insert(out.end(), kModemStatus, kModemStatus + 2);  // latency timer: status-only packet
  return out;
}

void KitModel::power_on_reset() {
  out_.clear();
  fifo_.clear();
  sync_fifo_ = false;
  control_ = stream_ = pll_control_ = pll_select_ = sweep_rate_ = vco_enable_ = vco_length_ = 0;
  pll_busy_polls_ = 0;
  pll_locked_ = vco_loaded_ = false;
  pll_counters_.clear();
  vco_.clear();
  ric_shift_ = {};
  spi_byte_ = spi_status_polls_ = 0;
  spi_last_read_ = 0;
  spi_frame_ = false;
}

}  // namespace omni::test
