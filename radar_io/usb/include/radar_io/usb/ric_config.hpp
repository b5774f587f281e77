#pragma once
// The RIC60A configuration string (docs/usb-protocol.md#ric-configuration-string): 19 bytes written as hex, e.g.
// "06-FE-00-69-60-7A-C0-00-00-00-00-2C-00-00-00-00-01-DC-64"; non-hex characters are skipped.
// The byte meanings are the vendor's; the kit sends them over its SPI master (radar_io/usb/kit.hpp).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace omni::usb {

inline constexpr std::size_t kRicConfigBytes = 19;
using RicConfig = std::array<std::uint8_t, kRicConfigBytes>;

// The configuration the thesis recorded with (docs/usb-protocol.md#ric-configuration-string).
inline constexpr std::string_view kDefaultRicConfig = "06-FE-00-69-60-7A-C0-00-00-00-00-2C-00-00-00-00-01-DC-64";

// Parses the hex digits of `text` (other characters are separators). Throws
// std::invalid_argument saying how many hex digits were found when there are not exactly 38.
RicConfig parse_ric_config(std::string_view text);

// Upper-case hex digits without separators: 38 for 19 bytes (the vendor's read-back report).
std::string hex_digits(std::span<const std::uint8_t> bytes);

// "06-FE-...": upper-case byte pairs joined by '-', the form RadarEcho.ric_config carries.
std::string dashed_hex(std::span<const std::uint8_t> bytes);

}  // namespace omni::usb
