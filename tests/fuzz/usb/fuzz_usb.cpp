// The USB kit's stream (radar_io/usb/stream.hpp, echo.hpp) as the kit reader runs it: bulk
// transfers stripped of their FTDI status bytes, framed into sweeps, grouped into RadarEcho
// messages. Also a register read reply and the RIC config text (radar_io/usb/ric_config.hpp).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "radar_io/usb/echo.hpp"
#include "radar_io/usb/protocol.hpp"
#include "radar_io/usb/ric_config.hpp"
#include "radar_io/usb/stream.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  // Byte 0: sweep data bytes B = 8 (1 + byte 0 % 32); byte 1: sweeps per acquisition 1 .. 8;
  // byte 2: transfer size in 64-byte packets 1 .. 16; byte 3: packet size 64 or 512.
  const std::size_t sweep_bytes = 8 * (1 + data[0] % 32);
  const int n_sweeps = 1 + data[1] % 8;
  const std::size_t packet_bytes = data[3] % 2 ? 512 : 64;
  const std::size_t transfer_bytes = packet_bytes * (1 + data[2] % 16);
  std::span<const std::uint8_t> stream(data + 4, size - 4);

  omni::usb::SweepAssembler assembler(sweep_bytes, n_sweeps);
  std::vector<omni::usb::AssembledSweep> sweeps;
  std::vector<std::uint8_t> fifo;
  while (!stream.empty() && !assembler.complete()) {
    const std::size_t n = std::min(transfer_bytes, stream.size());
    fifo.clear();
    (void)omni::usb::strip_ftdi_status(stream.first(n), fifo, packet_bytes);
    stream = stream.subspan(n);
    assembler.feed(fifo);
    for (auto& s : assembler.take()) sweeps.push_back(std::move(s));
  }
  if (!assembler.complete()) assembler.abort();
  for (auto& s : assembler.take()) sweeps.push_back(std::move(s));
  const omni::usb::EchoRunInfo info{100.0, 5.0e-3, static_cast<int>(2 * sweep_bytes), "06-FE"};
  (void)omni::usb::echoes_from_sweeps(sweeps, info);

  (void)omni::usb::parse_register_reply(std::span<const std::uint8_t>(data, std::min<std::size_t>(size, 8)));
  try {
    (void)omni::usb::parse_ric_config(std::string_view(reinterpret_cast<const char*>(data + 4), size - 4));
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
