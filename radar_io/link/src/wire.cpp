#include "radar_io/link/wire.hpp"

#include "bytes.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace omni::wire {
namespace {

using detail::Reader;
using detail::Writer;

std::vector<const std::vector<cfloat>*> channels_of(const RangeProfile& p) {
  std::vector<const std::vector<cfloat>*> c = {&p.rx1_up, &p.rx2_up, &p.rx1_down, &p.rx2_down};
  if (!p.rx3_up.empty() || !p.rx3_down.empty()) c.insert(c.end(), {&p.rx3_up, &p.rx3_down});
  return c;
}

void encode_payload(const SweepPacket& s, Writer& w) {
  const auto channels = channels_of(s.profile);
  const std::size_t n = s.profile.rx1_up.size();
  for (const auto* c : channels)
    if (c->size() != n) throw std::invalid_argument("wire: sweep channels differ in length");
  if (n > kMaxBins) throw std::invalid_argument("wire: sweep has more than 2^20 bins");
  if (s.sensor_index < 0 || s.sensor_index > 0xFFFF) throw std::invalid_argument("wire: sensor_index out of 0..65535");
  w.f64(s.stamp_s);
  w.f64(s.profile.bin_m);
  w.u16(static_cast<std::uint16_t>(s.sensor_index));
  w.u16(static_cast<std::uint16_t>(channels.size()));
  w.u32(static_cast<std::uint32_t>(n));
  for (const auto* c : channels)
    for (const cfloat& v : *c) w.f32(v.real()), w.f32(v.imag());
}

void encode_payload(const RadarEcho& e, Writer& w) {
  if (e.ric_config.size() > 0xFFFF) throw std::invalid_argument("wire: RIC config over 65535 bytes");
  if (e.packed_echo.size() > kMaxPayloadBytes / 4) throw std::invalid_argument("wire: echo too long");
  w.f64(e.stamp_s);
  w.f64(e.t_sweep_s);
  w.u16(e.n_sweeps);
  w.u16(static_cast<std::uint16_t>(e.ric_config.size()));
  w.u32(static_cast<std::uint32_t>(e.packed_echo.size()));
  w.bytes(e.ric_config.data(), e.ric_config.size());
  w.u32s(e.packed_echo);
}

void encode_payload(const PoseSample& p, Writer& w) {
  if (p.frame_id.size() > kMaxFrameIdBytes) throw std::invalid_argument("wire: frame id over 255 bytes");
  w.f64(p.stamp_s);
  for (int i = 0; i < 3; ++i) w.f64(p.p_frame_base[i]);
  w.f64(p.q_frame_base.x()), w.f64(p.q_frame_base.y()), w.f64(p.q_frame_base.z()), w.f64(p.q_frame_base.w());
  w.u8(p.twist ? 1 : 0);
  w.u8(static_cast<std::uint8_t>(p.frame_id.size()));
  if (p.twist) {
    for (int i = 0; i < 3; ++i) w.f64(p.twist->v_base_mps[i]);
    for (int i = 0; i < 3; ++i) w.f64(p.twist->w_base_rps[i]);
  }
  w.bytes(p.frame_id.data(), p.frame_id.size());
}

void encode_payload(const EndOfStream&, Writer&) {}

PacketType type_of(const Packet& p) {
  static constexpr PacketType kTypes[] = {PacketType::Sweep, PacketType::Echo, PacketType::Pose, PacketType::End};
  return kTypes[p.index()];
}

using Result = PayloadResult;
Result fail(std::string why) {
  return {EndOfStream{}, std::move(why)};
}

Result parse_sweep(Reader& r) {
  SweepPacket s;
  s.stamp_s = r.f64();
  s.profile.bin_m = r.f64();
  s.sensor_index = r.u16();
  const std::uint16_t n_channels = r.u16();
  const std::uint32_t n_bins = r.u32();
  if (!r.ok()) return fail("sweep: payload shorter than its 24-byte head");
  if (!std::isfinite(s.stamp_s)) return fail("sweep: stamp is not finite");
  if (!(std::isfinite(s.profile.bin_m) && s.profile.bin_m > 0.0)) return fail("sweep: bin_m must be finite and > 0");
  if (n_channels != 4 && n_channels != 6)
    return fail("sweep: " + std::to_string(n_channels) + " channels (4 or 6 expected)");
  if (n_bins == 0 || n_bins > kMaxBins) return fail("sweep: " + std::to_string(n_bins) + " bins (1 .. 2^20 expected)");
  if (r.remaining() != std::size_t{n_channels} * n_bins * 8)
    return fail("sweep: payload length does not match " + std::to_string(n_channels) + " x " + std::to_string(n_bins) +
                " complex floats");
  std::vector<cfloat>* out[] = {&s.profile.rx1_up,   &s.profile.rx2_up, &s.profile.rx1_down,
                                &s.profile.rx2_down, &s.profile.rx3_up, &s.profile.rx3_down};
  for (int c = 0; c < n_channels; ++c) {
    out[c]->resize(n_bins);
    for (std::uint32_t k = 0; k < n_bins; ++k) {
      const float re = r.f32(), im = r.f32();
      if (!std::isfinite(re) || !std::isfinite(im))
        return fail("sweep: sample of channel " + std::to_string(c) + " bin " + std::to_string(k) + " is not finite");
      (*out[c])[k] = {re, im};
    }
  }
  return {std::move(s), ""};
}

Result parse_echo(Reader& r) {
  RadarEcho e;
  e.stamp_s = r.f64();
  e.t_sweep_s = r.f64();
  const std::uint16_t n_sweeps = r.u16();
  const std::uint16_t ric_bytes = r.u16();
  const std::uint32_t n_words = r.u32();
  if (!r.ok()) return fail("echo: payload shorter than its 24-byte head");
  if (!std::isfinite(e.stamp_s)) return fail("echo: stamp is not finite");
  if (!(std::isfinite(e.t_sweep_s) && e.t_sweep_s > 0.0)) return fail("echo: t_sweep_s must be finite and > 0");
  if (n_sweeps < 1 || n_sweeps > 50) return fail("echo: n_sweeps " + std::to_string(n_sweeps) + " (1 .. 50 expected)");
  if (r.remaining() != std::size_t{ric_bytes} + std::size_t{n_words} * 4)
    return fail("echo: payload length does not match its RIC config and word counts");
  e.n_sweeps = static_cast<std::uint8_t>(n_sweeps);
  e.ric_config = r.text(ric_bytes);
  e.packed_echo.resize(n_words);
  r.u32s(e.packed_echo);
  return {std::move(e), ""};
}

Result parse_pose(Reader& r) {
  PoseSample p;
  p.stamp_s = r.f64();
  for (int i = 0; i < 3; ++i) p.p_frame_base[i] = r.f64();
  const double qx = r.f64(), qy = r.f64(), qz = r.f64(), qw = r.f64();
  const std::uint8_t flags = r.u8();
  const std::uint8_t frame_bytes = r.u8();
  if (!r.ok()) return fail("pose: payload shorter than its 66-byte head");
  if (flags > 1) return fail("pose: unknown flag bits " + std::to_string(flags));
  if (r.remaining() != (flags ? 48u : 0u) + frame_bytes)
    return fail("pose: payload length does not match its flags and frame id");
  if (flags) {
    BaseTwist t;
    for (int i = 0; i < 3; ++i) t.v_base_mps[i] = r.f64();
    for (int i = 0; i < 3; ++i) t.w_base_rps[i] = r.f64();
    if (!t.v_base_mps.allFinite() || !t.w_base_rps.allFinite()) return fail("pose: twist is not finite");
    p.twist = t;
  }
  p.frame_id = r.text(frame_bytes);
  if (p.frame_id.empty()) return fail("pose: empty frame id");
  if (!std::isfinite(p.stamp_s) || !p.p_frame_base.allFinite()) return fail("pose: stamp or position is not finite");
  const Eigen::Quaterniond q(qw, qx, qy, qz);
  if (!q.coeffs().allFinite() || std::abs(q.squaredNorm() - 1.0) > 0.01)
    return fail("pose: quaternion is not a unit quaternion (|q|^2 off by more than 0.01)");
  p.q_frame_base = q.normalized();
  return {std::move(p), ""};
}

}  // namespace

std::uint32_t crc32_of(std::span<const std::uint8_t> bytes) {
  uLong crc = ::crc32(0L, Z_NULL, 0);
  const std::uint8_t* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {  // zlib takes uInt lengths
    const auto n = static_cast<uInt>(std::min<std::size_t>(left, 1u << 30));
    crc = ::crc32(crc, p, n);
    p += n, left -= n;
  }
  return static_cast<std::uint32_t>(crc);
}

std::vector<std::uint8_t> encode(const Packet& packet, std::uint32_t sequence) {
  std::vector<std::uint8_t> out(kHeaderBytes);
  Writer payload(out);
  std::visit([&](const auto& p) { encode_payload(p, payload); }, packet);
  const std::size_t n = out.size() - kHeaderBytes;
  if (n > kMaxPayloadBytes) throw std::invalid_argument("wire: payload over 16 MiB");
  std::vector<std::uint8_t> head;
  Writer h(head);
  h.bytes(kMagicBytes, 4);
  h.u16(kVersion);
  h.u16(static_cast<std::uint16_t>(type_of(packet)));
  h.u32(sequence);
  h.u32(static_cast<std::uint32_t>(n));
  h.u32(crc32_of({out.data() + kHeaderBytes, n}));
  h.u32(crc32_of(head));
  std::memcpy(out.data(), head.data(), kHeaderBytes);
  return out;
}

HeaderResult parse_header(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < kHeaderBytes) return {{}, "header: fewer than 24 bytes"};
  Reader r(bytes.first(kHeaderBytes));
  r.u32();  // magic, matched by the caller
  Header h;
  h.version = r.u16();
  const std::uint16_t type = r.u16();
  h.sequence = r.u32();
  h.payload_bytes = r.u32();
  h.payload_crc = r.u32();
  const std::uint32_t header_crc = r.u32();
  if (header_crc != crc32_of(bytes.first(20))) return {{}, "header: CRC mismatch"};
  if (h.version != kVersion) return {{}, "header: unsupported version " + std::to_string(h.version)};
  if (type < 1 || type > 4) return {{}, "header: unknown packet type " + std::to_string(type)};
  h.type = static_cast<PacketType>(type);
  if (h.payload_bytes > kMaxPayloadBytes)
    return {{}, "header: payload of " + std::to_string(h.payload_bytes) + " bytes is over 16 MiB"};
  return {h, ""};
}

PayloadResult parse_payload(const Header& header, std::span<const std::uint8_t> payload) {
  if (payload.size() != header.payload_bytes) return fail("payload: length differs from the header's");
  if (crc32_of(payload) != header.payload_crc)
    return fail(std::string(type_name(header.type)) + ": payload CRC mismatch");
  Reader r(payload);
  switch (header.type) {
    case PacketType::Sweep:
      return parse_sweep(r);
    case PacketType::Echo:
      return parse_echo(r);
    case PacketType::Pose:
      return parse_pose(r);
    case PacketType::End:
      if (!payload.empty()) return fail("end: payload must be empty");
      return {EndOfStream{}, ""};
  }
  return fail("payload: unknown packet type");
}

const char* type_name(PacketType type) {
  switch (type) {
    case PacketType::Sweep:
      return "sweep";
    case PacketType::Echo:
      return "echo";
    case PacketType::Pose:
      return "pose";
    case PacketType::End:
      return "end";
  }
  return "?";
}

}  // namespace omni::wire
