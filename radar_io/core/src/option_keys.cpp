#include "radar_io/core/option_keys.hpp"

#include <charconv>

namespace omni {

std::string format_key_number(double v) {
  char buf[64];
  const auto fixed = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  if (fixed.ec == std::errc() && fixed.ptr - buf <= 12) return {buf, fixed.ptr};
  return {buf, std::to_chars(buf, buf + sizeof buf, v).ptr};
}

std::string KeyRange::str() const {
  if (!has_hi()) return (lo_open ? "> " : ">= ") + format_key_number(lo);
  return (lo_open ? "(" : "[") + format_key_number(lo) + ", " + format_key_number(hi) + (hi_open ? ")" : "]");
}

std::string KeyRange::violation(const std::string& got) const {
  return "must be " + std::string(has_hi() ? "in " : "") + str() + " (got " + got + ")";
}

}  // namespace omni
