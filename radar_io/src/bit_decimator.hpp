#pragma once
// Stage 1 of the fast range transform (range_fft_fast.hpp): the one-bit stream of all four
// channels decimated by 32 with integer arithmetic, four channels per machine word. Private.
//
// Per word i (= byte i of every channel) the SWAR moments of each byte give a triangle
// y_i = B8 * B8 (weights 1..8..1 over 15 samples, peak at sample 8 i - 1); the triangles are
// combined with (1 + z^-1)^2 (1 + z^-2)^2 = [1 2 3 4 3 2 1] and kept every 4th byte:
//   z_g = sum_t c_t y_{4g+3-t},  centre sample 32 g - 1,  weights summing to 1024,
// so volts = 4.8 z_g / 1024 - 1.2. Its response (group_response) has zeros of order >= 2 at
// every multiple of fs / 32: a sigma-delta's noise, strong at MHz, cannot fold into the beat
// band, which a plain popcount (first-order zeros) would let in ~10 dB below thermal noise.

#include <cstdint>
#include <span>
#include <vector>

namespace omni {

inline constexpr long kGroupSamples = 32;
inline constexpr int kGroupWeight = 1024;          // sum of the weights of z_g
inline constexpr std::uint64_t kGroupZeroVolt = 0x0100010001000100ull;  // 256 per lane = 0 V

// z_g for groups g = first_group .. first_group + out.size() - 1, lane c (16 bits) = channel c.
// A group needing samples outside [0, total_samples) reads kGroupZeroVolt. `scratch` holds
// the per-byte weighted counts (no allocation once sized).
void decimate_groups(std::span<const std::uint32_t> words, long total_samples, long first_group,
                     std::span<std::uint64_t> out, std::vector<std::uint64_t>& scratch);

// Amplitude response of z_g / 1024 at frequency f = x fs (real: the weights are symmetric
// about the centre sample).
double group_response(double x);

}  // namespace omni
