#include "radar_io/usb/protocol.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace omni::usb {

std::vector<FtdiRequest> ftdi_open_sequence() {
  const FtdiRequest purge_rx{kFtdiReset, kFtdiPurgeRx};
  const FtdiRequest purge_tx{kFtdiReset, kFtdiPurgeTx};
  return {
      {kFtdiSetBitMode, kFtdiSyncFifoMode, kFtdiIndex, 50},
      purge_rx,
      purge_tx,
      {kFtdiSetLatency, kFtdiLatencyMs},
      {kFtdiSetFlowCtrl, 0, kFtdiFlowRtsCts},
      purge_rx,
      purge_tx,
  };
}

std::uint32_t load_le32(std::span<const std::uint8_t> bytes, std::size_t offset) {
  return static_cast<std::uint32_t>(bytes[offset]) | static_cast<std::uint32_t>(bytes[offset + 1]) << 8 |
         static_cast<std::uint32_t>(bytes[offset + 2]) << 16 | static_cast<std::uint32_t>(bytes[offset + 3]) << 24;
}

void store_le32(std::uint32_t value, std::uint8_t* out) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<std::uint8_t>(value >> (8 * i));
}

WriteFrame encode_register_write(std::uint32_t address, std::uint32_t value) {
  WriteFrame f{};
  store_le32(0xFC000000u, f.data());
  store_le32(2, f.data() + 4);
  store_le32(address, f.data() + 8);
  store_le32(value, f.data() + 12);
  return f;
}

ReadFrame encode_register_read(std::uint32_t address) {
  ReadFrame f{};
  store_le32(0xFD000000u, f.data());
  store_le32(1, f.data() + 4);
  store_le32(address, f.data() + 8);
  return f;
}

std::optional<std::uint32_t> parse_register_reply(std::span<const std::uint8_t> reply) {
  if (reply.size() != kReplyBytes || load_le32(reply, 0) != 0xFF000000u) return std::nullopt;
  return load_le32(reply, 4);
}

std::uint32_t vco_length_word(int n_vco) {
  if (n_vco < 2 || n_vco > 4096)
    throw std::invalid_argument("VCO table length " + std::to_string(n_vco) + " outside 2 .. 4096");
  return static_cast<std::uint32_t>(n_vco - 1) << 20 | 0xFFFFFu;
}

std::uint32_t sweep_rate_word(int n_vco, double t_sweep_s) {
  if (!(t_sweep_s > 0.0)) throw std::invalid_argument("sweep time must be > 0");
  const double rate = std::trunc(static_cast<double>(vco_length_word(n_vco)) / (t_sweep_s * 1e6));
  if (rate < 1.0) throw std::invalid_argument("sweep time too long for the kit's rate register");
  return static_cast<std::uint32_t>(rate);
}

std::vector<RegisterWrite> pll_counter_writes(const PllCounters& counters) {
  std::vector<RegisterWrite> out;
  const std::pair<std::uint32_t, std::uint32_t> selects[] = {{0, counters.n}, {1, counters.m}, {4, counters.c0}};
  for (const auto& [select, value] : selects) {
    if (value == 1) {
      out.push_back({kRegPllSelect, select | 0x40});
      out.push_back({kRegPllValue, 1});
    } else {
      out.push_back({kRegPllSelect, select});
      out.push_back({kRegPllValue, value});
      out.push_back({kRegPllSelect, select | 0x10});
      out.push_back({kRegPllValue, value});
    }
  }
  return out;
}

std::size_t sweep_data_bytes(double f_acq_hz, double t_sweep_s) {
  // A tiny tolerance keeps products such as 25e6 * 502e-6 (12549.999...) from losing a sample.
  const double samples = std::floor(f_acq_hz * t_sweep_s * (1.0 + 1e-12));
  if (!(samples >= 2.0)) throw std::invalid_argument("sweep shorter than two samples");
  return static_cast<std::size_t>(samples) / 2;
}

}  // namespace omni::usb
