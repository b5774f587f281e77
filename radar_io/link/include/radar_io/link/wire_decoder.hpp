#pragma once
// Incremental decoder of a byte stream of wire packets (radar_io/link/wire.hpp). Corrupt or unknown packets
// are rejected with a reason and counted; the decoder then resynchronises on the next magic word,
// so one bad packet costs only itself.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "radar_io/link/wire.hpp"

namespace omni::wire {

struct DecoderStats {
  long packets = 0;                            // accepted packets
  long rejected = 0;                           // rejected packets (corrupt header or payload)
  long skipped_bytes = 0;                      // bytes discarded while looking for a magic word
  long sequence_gaps = 0;                      // sequence numbers skipped (lost or rejected packets)
  std::map<std::string, long> reject_reasons;  // reason (without offset) -> count
  std::string last_reject;                     // "byte offset N: reason" of the latest rejection
};

class StreamDecoder {
 public:
  // Appends received bytes.
  void feed(std::span<const std::uint8_t> bytes);

  // The next complete, valid packet, or std::nullopt when more bytes are needed. Rejections on
  // the way are counted in stats(); `sequence` of the returned packet is its header's.
  std::optional<Packet> next(std::uint32_t* sequence = nullptr);

  // Forgets buffered bytes and the expected sequence number (a new connection); keeps stats and
  // the running byte offset.
  void reset();

  // Bytes buffered but not yet decoded.
  std::size_t buffered() const { return buffer_.size() - pos_; }
  const DecoderStats& stats() const { return stats_; }

 private:
  void reject(const std::string& reason);
  void skip(std::size_t n);

  std::vector<std::uint8_t> buffer_;
  std::size_t pos_ = 0;   // first undecoded byte in buffer_
  long long offset_ = 0;  // stream offset of buffer_[pos_]
  std::optional<std::uint32_t> expected_sequence_;
  DecoderStats stats_;
};

}  // namespace omni::wire
