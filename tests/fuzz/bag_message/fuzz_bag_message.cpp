// One bag message's bytes through the decoder BagReader runs on every message
// (radar_io/bag/message_decoder.hpp); a decoded RadarEcho then goes through the EchoDecoder
// (radar_io/signal/echo_decoder.hpp) and its sweeps are unpacked, as the bag source does.
#include <cstddef>
#include <cstdint>

#include "radar_io/bag/message_decoder.hpp"
#include "radar_io/signal/echo_decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  // The first byte picks the topic's message type.
  const auto kind = static_cast<omni::BagTopicKind>(data[0] % 4);
  static omni::BagMessageDecoder decoder;  // reused across messages, as the reader does
  static omni::BagMessage message;
  if (!decoder.decode(kind, data + 1, static_cast<std::uint32_t>(size - 1), message)) return 0;
  if (kind != omni::BagTopicKind::Radar) return 0;
  omni::EchoDecoder echo_decoder(64.0e3);
  const auto layout = echo_decoder.accept(message.echo);
  if (!layout) return 0;
  omni::SweepSamples samples;
  for (int j = 0; j < layout->n_sweeps; ++j) omni::decode_sweep(message.echo, *layout, j, samples);
  return 0;
}
