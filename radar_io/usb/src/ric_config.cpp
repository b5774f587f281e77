#include "radar_io/usb/ric_config.hpp"

#include <stdexcept>

namespace omni::usb {
namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

constexpr char kDigits[] = "0123456789ABCDEF";

}  // namespace

RicConfig parse_ric_config(std::string_view text) {
  RicConfig out{};
  std::size_t digits = 0;
  for (const char c : text) {
    const int v = hex_value(c);
    if (v < 0) continue;
    if (digits < 2 * kRicConfigBytes) {
      auto& byte = out[digits / 2];
      byte = static_cast<std::uint8_t>(byte << 4 | v);
    }
    ++digits;
  }
  if (digits != 2 * kRicConfigBytes)
    throw std::invalid_argument("RIC configuration '" + std::string(text) + "' has " + std::to_string(digits) +
                                " hex digits, expected 38 (19 bytes)");
  return out;
}

std::string hex_digits(std::span<const std::uint8_t> bytes) {
  std::string s;
  s.reserve(2 * bytes.size());
  for (const std::uint8_t b : bytes) {
    s += kDigits[b >> 4];
    s += kDigits[b & 0xF];
  }
  return s;
}

std::string dashed_hex(std::span<const std::uint8_t> bytes) {
  std::string s;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    if (i) s += '-';
    s += kDigits[bytes[i] >> 4];
    s += kDigits[bytes[i] & 0xF];
  }
  return s;
}

}  // namespace omni::usb
