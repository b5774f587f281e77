#pragma once
// The radar link's wire format, version 1 (README.md, "Wire format"): length-prefixed,
// little-endian packets carrying range-profile sweeps, raw RadarEcho messages, odometry poses and
// the end of a stream. Pure byte functions: sockets are in radar_io/link/socket.hpp, the resynchronising
// stream decoder in radar_io/link/wire_decoder.hpp.
//
// Header (24 bytes): u32 magic 'O' 'M' 'N' 'I' | u16 version | u16 type | u32 sequence number |
// u32 payload length | u32 CRC-32 of the payload | u32 CRC-32 of the 20 header bytes before it.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "radar_io/core/pose_sample.hpp"
#include "radar_io/core/radar_echo.hpp"
#include "radar_io/core/types.hpp"

namespace omni::wire {

inline constexpr std::uint8_t kMagicBytes[4] = {'O', 'M', 'N', 'I'};
inline constexpr std::uint16_t kVersion = 1;
inline constexpr std::size_t kHeaderBytes = 24;
inline constexpr std::uint32_t kMaxPayloadBytes = 16u << 20;  // 16 MiB
inline constexpr std::uint32_t kMaxBins = 1u << 20;           // range bins per channel
inline constexpr std::size_t kMaxFrameIdBytes = 255;

enum class PacketType : std::uint16_t { Sweep = 1, Echo = 2, Pose = 3, End = 4 };

// One range-profile sweep (payload of type 1).
struct SweepPacket {
  double stamp_s = 0.0;
  int sensor_index = 0;  // 0 .. 65535
  RangeProfile profile;  // 4 channels, or 6 with rx3_up / rx3_down
};

// The sender's stream has ended (type 4, empty payload); no more packets follow.
struct EndOfStream {};

using Packet = std::variant<SweepPacket, RadarEcho, PoseSample, EndOfStream>;

struct Header {
  std::uint16_t version = kVersion;
  PacketType type = PacketType::Sweep;
  std::uint32_t sequence = 0;
  std::uint32_t payload_bytes = 0;
  std::uint32_t payload_crc = 0;
};

// The whole packet (header + payload). Throws std::invalid_argument for a packet the format
// cannot carry: channel vectors of unequal length, 5 channels, sensor_index out of 0..65535, a
// frame id longer than 255 bytes, more than 65535 RIC config bytes or a payload over the limit.
std::vector<std::uint8_t> encode(const Packet& packet, std::uint32_t sequence);

// CRC-32 (zlib's) of bytes.
std::uint32_t crc32_of(std::span<const std::uint8_t> bytes);

// The header at the start of `bytes` (at least kHeaderBytes, magic already matched), or an empty
// Header with `error` set: header CRC mismatch, unsupported version, unknown type, payload over
// kMaxPayloadBytes.
struct HeaderResult {
  Header header;
  std::string error;
};
HeaderResult parse_header(std::span<const std::uint8_t> bytes);

// The packet of a payload whose header passed parse_header: checks the payload CRC, the layout
// (exact length) and the values (finite, bin_m > 0, unit quaternion within 0.01 of |q|^2 = 1,
// normalised; n_sweeps 1..50; ...). `error` names the field when the payload is rejected.
struct PayloadResult {
  Packet packet;
  std::string error;
};
PayloadResult parse_payload(const Header& header, std::span<const std::uint8_t> payload);

// "sweep", "echo", "pose", "end".
const char* type_name(PacketType type);

}  // namespace omni::wire
