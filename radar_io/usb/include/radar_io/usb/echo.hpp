#pragma once
// Sweeps read from the kit -> RadarEcho messages in the recorded layout (docs/data-formats.md#packed-echo-layout),
// so USB data goes through the same decoder as bags. Pure functions.

#include <span>
#include <string>
#include <vector>

#include "radar_io/core/radar_echo.hpp"
#include "radar_io/usb/stream.hpp"

namespace omni::usb {

// What one acquisition's messages carry besides the samples.
struct EchoRunInfo {
  double start_stamp_s = 0.0;  // host clock when the acquisition was started (as the thesis's node)
  double t_sweep_s = 5.0e-3;
  int samples_per_sweep = 125000;  // N_s = round(fs * t_sweep) per channel
  std::string ric_config;          // "06-FE-..."
};

// Groups sweeps with consecutive indices (a glitch splits an acquisition) into one message
// each. A run starting at sweep j is stamped start + j t_sweep and holds its n sweeps back to
// back at sample offsets k N_s, exactly ceil(n N_s / 8) words (no padding). Sweep data bytes
// are words of the kit's FIFO: byte 4 w + c is channel c, most significant bit first; samples
// beyond a sweep's B bytes (only when 2 B < N_s) are zero. Throws std::invalid_argument for
// samples_per_sweep < 1 or sweeps out of index order.
std::vector<RadarEcho> echoes_from_sweeps(std::span<const AssembledSweep> sweeps, const EchoRunInfo& info);

}  // namespace omni::usb
