// The radar link's wire format (radar_io/link/wire.hpp, wire_decoder.hpp) on arbitrary bytes.
// Byte 0 < 0x80: the rest is a TCP byte stream fed to the StreamDecoder in reads of byte 0 bytes
// (0: all at once), as recv() splits it. Byte 0 >= 0x80: the rest is the payload of a packet of
// type 1 + (byte 0 & 3) with its CRC made right, for parse_payload (mutations of a whole stream
// seldom get past the CRCs). Every packet accepted must encode again.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>

#include "radar_io/link/wire_decoder.hpp"

namespace {

void check_encodes(const omni::wire::Packet& packet, std::uint32_t sequence) {
  if (omni::wire::encode(packet, sequence).size() < omni::wire::kHeaderBytes) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  std::span<const std::uint8_t> bytes(data + 1, size - 1);
  if (data[0] >= 0x80) {
    omni::wire::Header header;
    header.type = static_cast<omni::wire::PacketType>(1 + (data[0] & 3));
    header.payload_bytes = static_cast<std::uint32_t>(bytes.size());
    header.payload_crc = omni::wire::crc32_of(bytes);
    const omni::wire::PayloadResult r = omni::wire::parse_payload(header, bytes);
    if (r.error.empty()) check_encodes(r.packet, 7);
    return 0;
  }
  const std::size_t chunk = data[0] == 0 ? size : data[0];
  omni::wire::StreamDecoder decoder;
  while (true) {
    const std::size_t n = std::min(chunk, bytes.size());
    decoder.feed(bytes.first(n));
    bytes = bytes.subspan(n);
    std::uint32_t sequence = 0;
    while (auto packet = decoder.next(&sequence)) check_encodes(*packet, sequence);
    if (bytes.empty()) break;
  }
  decoder.reset();
  return 0;
}
