#pragma once
// The VCO tuning curve the kit plays once per sweep (docs/usb-protocol.md#vco-table, doc "VCO upload order"):
// volts in [0, 3] sent as 12-bit DAC codes. The default is the 4094-value triangle; a measured
// curve can come from a text file (the vendor's Matlab scripts measure one, thesis appendix A.1).

#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <vector>

#include "radar_io/usb/protocol.hpp"

namespace omni::usb {

inline constexpr int kDefaultVcoSamples = 4094;
inline constexpr int kMaxVcoSamples = 4096;
inline constexpr double kVcoFullScaleV = 3.0;  // DAC code 4095
inline constexpr double kVcoVoltsPerCode = kVcoFullScaleV / 4095.0;

// The default curve: 2047 samples rising linearly from 0 V to 3 V, then the same falling back.
std::vector<double> default_vco_triangle_v();

// DAC code of each voltage: round(v / (3 / 4095)) (docs/usb-protocol.md#vco-table). Throws
// std::invalid_argument naming the sample index for a value outside [0, 3] V, and for a table
// with fewer than 2 or more than 4096 samples.
std::vector<std::uint16_t> vco_dac_codes(std::span<const double> volts);

// The upload: enable mask to 0x200000C, the length word to 0x2000008, sample i to
// 0x2004000 + 4 i, then 4 to 0x2000000. `enable_mask`: bit 0 VTUNE1, bit 1 VTUNE2.
std::vector<RegisterWrite> vco_upload_writes(std::span<const std::uint16_t> dac_codes, std::uint32_t enable_mask);

// A bad VCO table file; what() reads "FILE:LINE: message" (or "FILE: message").
class VcoTableError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads volts from a text file: numbers separated by white space, commas or semicolons; '#'
// starts a comment up to the end of the line. Checks the count (2 .. 4096) and range [0, 3] V.
std::vector<double> load_vco_table(const std::filesystem::path& file);

}  // namespace omni::usb
