#include "radar_io/usb/vco.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <string>

namespace omni::usb {

std::vector<double> default_vco_triangle_v() {
  constexpr int kHalf = kDefaultVcoSamples / 2;
  std::vector<double> v(kDefaultVcoSamples);
  for (int i = 0; i < kHalf; ++i) {
    const double up = kVcoFullScaleV * i / (kHalf - 1);
    v[i] = up;
    v[kDefaultVcoSamples - 1 - i] = up;
  }
  return v;
}

std::vector<std::uint16_t> vco_dac_codes(std::span<const double> volts) {
  if (volts.size() < 2 || volts.size() > static_cast<std::size_t>(kMaxVcoSamples))
    throw std::invalid_argument("VCO table has " + std::to_string(volts.size()) + " samples, expected 2 .. 4096");
  std::vector<std::uint16_t> codes(volts.size());
  for (std::size_t i = 0; i < volts.size(); ++i) {
    if (!(volts[i] >= 0.0 && volts[i] <= kVcoFullScaleV))
      throw std::invalid_argument("VCO sample " + std::to_string(i) + " (" + std::to_string(volts[i]) +
                                  " V) outside [0, 3] V");
    codes[i] = static_cast<std::uint16_t>(std::lround(volts[i] / kVcoVoltsPerCode));
  }
  return codes;
}

std::vector<RegisterWrite> vco_upload_writes(std::span<const std::uint16_t> dac_codes, std::uint32_t enable_mask) {
  std::vector<RegisterWrite> w;
  w.reserve(dac_codes.size() + 3);
  w.push_back({kRegVcoEnable, enable_mask});
  w.push_back({kRegVcoLength, vco_length_word(static_cast<int>(dac_codes.size()))});
  for (std::size_t i = 0; i < dac_codes.size(); ++i)
    w.push_back({kRegVcoTable + static_cast<std::uint32_t>(4 * i), dac_codes[i]});
  w.push_back({kRegAcquire, kVcoTableDone});
  return w;
}

std::vector<double> load_vco_table(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::ifstream in(file);
  if (!in) throw VcoTableError(name + ": cannot read the VCO table");
  std::vector<double> volts;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::size_t pos = 0;
    while (true) {
      pos = line.find_first_not_of(" \t\r,;", pos);
      if (pos == std::string::npos) break;
      const std::size_t end = std::min(line.find_first_of(" \t\r,;", pos), line.size());
      double v = 0.0;
      const auto [ptr, ec] = std::from_chars(line.data() + pos, line.data() + end, v);
      const std::string token = line.substr(pos, end - pos);
      if (ec != std::errc() || ptr != line.data() + end)
        throw VcoTableError(name + ":" + std::to_string(line_no) + ": '" + token + "' is not a number");
      if (!(v >= 0.0 && v <= kVcoFullScaleV))
        throw VcoTableError(name + ":" + std::to_string(line_no) + ": " + token + " V outside [0, 3] V");
      volts.push_back(v);
      pos = end;
    }
  }
  if (volts.size() < 2 || volts.size() > static_cast<std::size_t>(kMaxVcoSamples))
    throw VcoTableError(name + ": " + std::to_string(volts.size()) + " samples, expected 2 .. 4096");
  return volts;
}

}  // namespace omni::usb
