#include "radar_io/link/wire_decoder.hpp"

#include <algorithm>
#include <cstring>

namespace omni::wire {

void StreamDecoder::feed(std::span<const std::uint8_t> bytes) {
  if (pos_ > 0 && pos_ * 2 >= buffer_.size()) {  // compact: keep the buffer near its content
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(pos_));
    pos_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

void StreamDecoder::skip(std::size_t n) {
  pos_ += n;
  offset_ += static_cast<long long>(n);
}

void StreamDecoder::reject(const std::string& reason) {
  ++stats_.rejected;
  ++stats_.reject_reasons[reason];
  stats_.last_reject = "byte offset " + std::to_string(offset_) + ": " + reason;
}

std::optional<Packet> StreamDecoder::next(std::uint32_t* sequence) {
  while (true) {
    // Find the magic word.
    const auto begin = buffer_.begin() + static_cast<std::ptrdiff_t>(pos_);
    const auto it = std::search(begin, buffer_.end(), std::begin(kMagicBytes), std::end(kMagicBytes));
    if (it != begin) {
      // Keep a possible partial magic word at the end of the buffer.
      const std::size_t found = static_cast<std::size_t>(it - buffer_.begin());
      const std::size_t keep = it == buffer_.end() ? std::min<std::size_t>(buffered(), 3) : 0;
      const std::size_t n = found - pos_ - keep;
      stats_.skipped_bytes += static_cast<long>(n);
      skip(n);
      if (it == buffer_.end()) return std::nullopt;
    }
    if (buffered() < kHeaderBytes) return std::nullopt;
    const std::span<const std::uint8_t> rest(buffer_.data() + pos_, buffered());
    const HeaderResult h = parse_header(rest);
    if (!h.error.empty()) {
      reject(h.error);
      skip(1);  // resynchronise on the next magic word
      continue;
    }
    if (rest.size() < kHeaderBytes + h.header.payload_bytes) return std::nullopt;
    PayloadResult p = parse_payload(h.header, rest.subspan(kHeaderBytes, h.header.payload_bytes));
    if (!p.error.empty()) {
      reject(p.error);
      skip(1);
      continue;
    }
    skip(kHeaderBytes + h.header.payload_bytes);
    ++stats_.packets;
    if (expected_sequence_) {
      // Packets skipped ahead of this one; a jump backwards is a restarted sender, not a gap.
      const std::uint32_t ahead = h.header.sequence - *expected_sequence_;
      if (ahead < (1u << 31)) stats_.sequence_gaps += static_cast<long>(ahead);
    }
    expected_sequence_ = h.header.sequence + 1;
    if (sequence) *sequence = h.header.sequence;
    return std::move(p.packet);
  }
}

void StreamDecoder::reset() {
  offset_ += static_cast<long long>(buffered());
  buffer_.clear();
  pos_ = 0;
  expected_sequence_.reset();
}

}  // namespace omni::wire
