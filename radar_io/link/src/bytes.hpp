#pragma once
// Little-endian byte writing and bounds-checked reading for the wire format (radar_io/link/src/wire.cpp).

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace omni::wire::detail {

static_assert(std::numeric_limits<float>::is_iec559 && std::numeric_limits<double>::is_iec559);

// Appends little-endian values.
class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void f32(float v) { le(std::bit_cast<std::uint32_t>(v), 4); }
  void f64(double v) { le(std::bit_cast<std::uint64_t>(v), 8); }
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    out_.insert(out_.end(), p, p + n);
  }
  // Little-endian words in one copy where the host is little-endian (a packed echo is ~6 KB).
  void u32s(std::span<const std::uint32_t> words) {
    if constexpr (std::endian::native == std::endian::little) {
      bytes(words.data(), words.size_bytes());
    } else {
      for (const std::uint32_t w : words) u32(w);
    }
  }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>& out_;
};

// Reads little-endian values; every read is bounds-checked (ok() turns false, values read 0).
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  float f32() { return std::bit_cast<float>(static_cast<std::uint32_t>(le(4))); }
  double f64() { return std::bit_cast<double>(le(8)); }
  std::string text(std::size_t n) {
    if (!take(n)) return {};
    return {reinterpret_cast<const char*>(in_.data() + pos_ - n), n};
  }
  // Fills `words` with little-endian words (one copy on a little-endian host).
  void u32s(std::span<std::uint32_t> words) {
    if constexpr (std::endian::native == std::endian::little) {
      if (!take(words.size_bytes())) {
        std::fill(words.begin(), words.end(), 0u);
        return;
      }
      // An empty vector's data() may be null, and memcpy's pointers must not be (even for 0
      // bytes): fuzz_echo's find, an echo packet of 0 words (UBSan nonnull-attribute).
      if (words.empty()) return;
      std::memcpy(words.data(), in_.data() + pos_ - words.size_bytes(), words.size_bytes());
    } else {
      for (std::uint32_t& w : words) w = u32();
    }
  }
  std::size_t remaining() const { return in_.size() - pos_; }
  bool ok() const { return ok_; }

 private:
  bool take(std::size_t n) {
    if (!ok_ || remaining() < n) return ok_ = false;
    pos_ += n;
    return true;
  }
  std::uint64_t le(int n) {
    if (!take(static_cast<std::size_t>(n))) return 0;
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= std::uint64_t{in_[pos_ - static_cast<std::size_t>(n - i)]} << (8 * i);
    return v;
  }
  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace omni::wire::detail
