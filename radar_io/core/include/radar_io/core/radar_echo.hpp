#pragma once
// One recorded or live `omniradar/RadarEcho` message (docs/data-formats.md#radarecho-message): packed one-bit
// samples of the four channels, as bags, USB and TCP deliver them. Decoding: radar_io/signal/echo_decoder.hpp.

#include <cstdint>
#include <string>
#include <vector>

namespace omni {

struct RadarEcho {
  double stamp_s = 0.0;                    // header stamp: start of sweep 0
  std::string ric_config;                  // 19 bytes as hex, e.g. "06-FE-00-69-..."
  std::uint8_t n_sweeps = 1;               // sweeps back to back in this message (1-50)
  double t_sweep_s = 5.0e-3;               // one whole triangle (rising + falling half), seconds
  std::vector<std::uint32_t> packed_echo;  // word i, byte c = channel c, MSB = earliest sample
};

}  // namespace omni
