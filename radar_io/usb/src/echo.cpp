#include "radar_io/usb/echo.hpp"

#include <stdexcept>

#include "radar_io/usb/protocol.hpp"

namespace omni::usb {
namespace {

// Sample s of channel c of a sweep's FIFO bytes (0 beyond the bytes received).
int sample_bit(const std::vector<std::uint8_t>& data, std::size_t s, int c) {
  const std::size_t byte = 4 * (s / 8) + static_cast<std::size_t>(c);
  if (byte >= data.size()) return 0;
  return (data[byte] >> (7 - s % 8)) & 1;
}

// Writes sweep k of a run at sample offset k * n_s into `words` (docs/data-formats.md#packed-echo-layout).
void place_sweep(const std::vector<std::uint8_t>& data, std::size_t k, std::size_t n_s,
                 std::vector<std::uint32_t>& words) {
  if (n_s % 8 == 0) {  // whole words: a plain little-endian copy
    const std::size_t first = k * n_s / 8;
    for (std::size_t w = 0; w < n_s / 8; ++w) words[first + w] = 4 * w + 3 < data.size() ? load_le32(data, 4 * w) : 0u;
    return;
  }
  for (std::size_t s = 0; s < n_s; ++s) {
    const std::size_t g = k * n_s + s;
    for (int c = 0; c < 4; ++c)
      if (sample_bit(data, s, c)) words[g / 8] |= 1u << (8 * c + 7 - static_cast<int>(g % 8));
  }
}

RadarEcho make_echo(std::span<const AssembledSweep> run, const EchoRunInfo& info) {
  const auto n_s = static_cast<std::size_t>(info.samples_per_sweep);
  RadarEcho echo;
  echo.stamp_s = info.start_stamp_s + run.front().index * info.t_sweep_s;
  echo.ric_config = info.ric_config;
  echo.n_sweeps = static_cast<std::uint8_t>(run.size());
  echo.t_sweep_s = info.t_sweep_s;
  echo.packed_echo.assign((run.size() * n_s + 7) / 8, 0u);
  for (std::size_t k = 0; k < run.size(); ++k) place_sweep(run[k].data, k, n_s, echo.packed_echo);
  return echo;
}

}  // namespace

std::vector<RadarEcho> echoes_from_sweeps(std::span<const AssembledSweep> sweeps, const EchoRunInfo& info) {
  if (info.samples_per_sweep < 1) throw std::invalid_argument("echoes_from_sweeps: samples_per_sweep must be >= 1");
  std::vector<RadarEcho> out;
  std::size_t begin = 0;
  for (std::size_t i = 1; i <= sweeps.size(); ++i) {
    if (i < sweeps.size() && sweeps[i].index <= sweeps[i - 1].index)
      throw std::invalid_argument("echoes_from_sweeps: sweeps out of index order");
    if (i == sweeps.size() || sweeps[i].index != sweeps[i - 1].index + 1) {
      out.push_back(make_echo(sweeps.subspan(begin, i - begin), info));
      begin = i;
    }
  }
  return out;
}

}  // namespace omni::usb
