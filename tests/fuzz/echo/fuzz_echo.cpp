// RadarEcho decoding as the link source does it: a wire echo payload (radar_io/link/wire.hpp,
// type 2) parsed, checked by the EchoDecoder (radar_io/signal/echo_decoder.hpp) and every sweep
// of an accepted message unpacked.
#include <cstddef>
#include <cstdint>
#include <span>
#include <variant>

#include "radar_io/link/wire.hpp"
#include "radar_io/signal/echo_decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  // The first byte picks the sample rate the messages are read with (radar.sample_rate_hz).
  static constexpr double kRates_hz[] = {25.0e6, 1.0e6, 64.0e3, 8.0e3};
  const double rate_hz = kRates_hz[data[0] % 4];
  const std::span<const std::uint8_t> payload(data + 1, size - 1);
  omni::wire::Header header;
  header.type = omni::wire::PacketType::Echo;
  header.payload_bytes = static_cast<std::uint32_t>(payload.size());
  header.payload_crc = omni::wire::crc32_of(payload);
  const omni::wire::PayloadResult parsed = omni::wire::parse_payload(header, payload);
  if (!parsed.error.empty()) return 0;
  const auto* echo = std::get_if<omni::RadarEcho>(&parsed.packet);
  if (!echo) __builtin_trap();  // an echo header yields an echo or an error
  omni::EchoDecoder decoder(rate_hz);
  const auto layout = decoder.accept(*echo);
  if (!layout) return 0;
  omni::SweepSamples samples;
  for (int j = 0; j < layout->n_sweeps; ++j) omni::decode_sweep(*echo, *layout, j, samples);
  return 0;
}
