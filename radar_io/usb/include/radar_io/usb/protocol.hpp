#pragma once
// The RIC60A kit's USB protocol as pure functions (docs/usb-protocol.md): FTDI FT232H
// set-up requests, the kit's register frames, register addresses and bits, and the values the
// host computes (sweep rate, VCO length word, reference-clock counters, bytes per sweep).
// No I/O here: radar_io/usb/kit.hpp sends these over a UsbTransport.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace omni::usb {

// Device identity (doc "Device and USB set-up").
inline constexpr std::uint16_t kVendorId = 0x0403;
inline constexpr std::uint16_t kProductId = 0x6014;
inline constexpr std::string_view kProductName = "Omniradar-Radar Kit v3";
inline constexpr std::uint8_t kInterface = 0;
inline constexpr std::uint8_t kEndpointIn = 0x81;
inline constexpr std::uint8_t kEndpointOut = 0x02;
inline constexpr std::size_t kPacketBytes = 512;      // high-speed bulk packet
inline constexpr std::size_t kStatusBytes = 2;        // FTDI modem status at every packet start
inline constexpr std::size_t kTransferBytes = 65536;  // "USB transfer sizes 65536"

// The udev rule that lets non-root users open the kit (doc, [read]).
inline constexpr std::string_view kUdevRule = R"(SUBSYSTEM=="usb", ATTRS{idVendor}=="0403", ATTRS{idProduct}=="6014", )"
                                              R"(ATTRS{product}=="Omniradar-Radar Kit v3", MODE="0666")";

// FTDI vendor requests (bmRequestType 0x40, wIndex 1 = interface A).
inline constexpr std::uint8_t kFtdiRequestType = 0x40;
inline constexpr std::uint16_t kFtdiIndex = 1;
inline constexpr std::uint8_t kFtdiReset = 0x00;        // wValue 1 purge RX, 2 purge TX
inline constexpr std::uint8_t kFtdiSetFlowCtrl = 0x02;  // wIndex 0x0101: RTS/CTS on interface A
inline constexpr std::uint8_t kFtdiSetLatency = 0x09;   // wValue = milliseconds
inline constexpr std::uint8_t kFtdiSetBitMode = 0x0B;   // wValue = mode << 8 | mask
inline constexpr std::uint16_t kFtdiPurgeRx = 1;
inline constexpr std::uint16_t kFtdiPurgeTx = 2;
inline constexpr std::uint16_t kFtdiFlowRtsCts = 0x0101;
inline constexpr std::uint16_t kFtdiSyncFifoMode = 0x40FF;  // mode 0x40 (sync 245 FIFO), mask 0xFF
inline constexpr std::uint16_t kFtdiLatencyMs = 2;

// One vendor OUT control request without data.
struct FtdiRequest {
  std::uint8_t request = 0;
  std::uint16_t value = 0;
  std::uint16_t index = kFtdiIndex;
  int wait_after_ms = 0;  // pause the host makes after this request
  bool operator==(const FtdiRequest&) const = default;
};

// The synchronous-FIFO open sequence: bit mode 0x40FF (then 50 ms), purge RX and TX, latency
// 2 ms, RTS/CTS flow control, purge RX and TX again. Transfer size and the 1 s timeouts are host
// settings, not requests.
std::vector<FtdiRequest> ftdi_open_sequence();

// Register addresses (doc table).
inline constexpr std::uint32_t kRegAcquire = 0x2000000;  // (n << 8) | 1 starts n sweeps; 4 after a VCO upload
inline constexpr std::uint32_t kRegSweepRate = 0x2000004;
inline constexpr std::uint32_t kRegVcoLength = 0x2000008;
inline constexpr std::uint32_t kRegVcoEnable = 0x200000C;  // bit 0 VTUNE1, bit 1 VTUNE2
inline constexpr std::uint32_t kRegVcoTable = 0x2004000;   // + 4 i
inline constexpr std::uint32_t kRegSpiLegacy = 0x2008000;
inline constexpr std::uint32_t kRegSpi = 0x2008020;  // SPI master of the RIC configuration
inline constexpr std::uint32_t kRegPllControl = 0x2008040;
inline constexpr std::uint32_t kRegPllSelect = 0x2008044;
inline constexpr std::uint32_t kRegPllValue = 0x2008048;
inline constexpr std::uint32_t kRegControl = 0x2008050;
inline constexpr std::uint32_t kRegStream = 0x2008060;
inline constexpr std::uint32_t kRegFirmware = 0x2008070;
inline constexpr std::uint32_t kVcoTableDone = 4;  // written to kRegAcquire after an upload

// Bits of kRegControl (numbered from 0, as the doc numbers bit 0 of the PLL status).
inline constexpr std::uint32_t kCtrlLed = 1u << 1;
inline constexpr std::uint32_t kCtrlModuleEnable = 1u << 2;
inline constexpr std::uint32_t kCtrlRadarReset = 1u << 3;  // active low: cleared = in reset
inline constexpr std::uint32_t kCtrlP0 = 1u << 4;
inline constexpr std::uint32_t kCtrlRicBit2 = 1u << 5;  // copy of bit 2 of RIC config byte 0
inline constexpr std::uint32_t kCtrlAcqClockReset = 1u << 6;

// SPI master register offsets from its base.
inline constexpr std::uint32_t kSpiRead = 0x0, kSpiWrite = 0x4, kSpiStatus = 0x8, kSpiFrame = 0xC, kSpiEnd = 0x14;
inline constexpr std::uint32_t kSpiFrameOn = 0x400;
inline constexpr std::uint32_t kSpiDone = 1u << 7, kSpiError = 1u << 8;

// Register frames, all words little-endian 32-bit.
using WriteFrame = std::array<std::uint8_t, 16>;  // 00 00 00 FC, 02 00 00 00, address, value
using ReadFrame = std::array<std::uint8_t, 12>;   // 00 00 00 FD, 01 00 00 00, address
inline constexpr std::size_t kReplyBytes = 8;     // 00 00 00 FF, value

WriteFrame encode_register_write(std::uint32_t address, std::uint32_t value);
ReadFrame encode_register_read(std::uint32_t address);
// The value of a read reply; std::nullopt unless `reply` is 8 bytes starting 00 00 00 FF.
std::optional<std::uint32_t> parse_register_reply(std::span<const std::uint8_t> reply);

// Little-endian word at bytes[offset .. offset + 3] (caller guarantees the size).
std::uint32_t load_le32(std::span<const std::uint8_t> bytes, std::size_t offset);
void store_le32(std::uint32_t value, std::uint8_t* out);

// ((n_vco - 1) << 20) | 0xFFFFF for a VCO table of n_vco samples (2 .. 4096).
std::uint32_t vco_length_word(int n_vco);
// trunc(vco_length_word(n_vco) / t_sweep_us): 858574 for 4094 samples and 5 ms.
// Throws std::invalid_argument for n_vco outside 2 .. 4096 or t_sweep_s <= 0.
std::uint32_t sweep_rate_word(int n_vco, double t_sweep_s);

// Reference clock: f_acq = 50 MHz * M / (N * C0); the vendor uses M = 6, N = 1, C0 = 12.
inline constexpr double kPllInputHz = 50.0e6;
struct PllCounters {
  std::uint32_t n = 1, m = 6, c0 = 12;
  double f_acq_hz() const { return kPllInputHz * m / (static_cast<double>(n) * c0); }
};
// One register write of a sequence.
struct RegisterWrite {
  std::uint32_t address = 0, value = 0;
  bool operator==(const RegisterWrite&) const = default;
};
// The counter writes between "write 1 to the PLL control" and "write 2": per counter (N select 0,
// M select 1, C0 select 4) either (select | 0x40, 1) for value 1, or (select, v), (select | 0x10, v),
// each as a write of the select register then the value register.
std::vector<RegisterWrite> pll_counter_writes(const PllCounters& counters);

// Data bytes of one sweep: trunc(f_acq * t_sweep) / 2 (62500 for 25 MHz and 5 ms).
std::size_t sweep_data_bytes(double f_acq_hz, double t_sweep_s);

// Sweep header: 80 00 00 00, L (length in words).
inline constexpr std::size_t kSweepHeaderBytes = 8;
inline constexpr std::uint32_t kSweepToken = 0x00000080;  // the bytes 80 00 00 00, little-endian

}  // namespace omni::usb
