#pragma once
// Synthetic sweep payload for the kit emulator, in the kit's FIFO layout (docs/data-formats.md#packed-echo-layout:
// byte 4 w + c of a sweep holds samples 8 w .. 8 w + 7 of channel c, earliest in the MSB):
// one target's beat tone, rising half at +f_R, falling half at -f_R (docs/frames-and-signs.md#signal-model), Rx2
// shifted by a fixed DOA phase, plus seeded Gaussian noise, quantised to one bit.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace omni::test {

struct SynthTone;

// `bytes` data bytes (2 * bytes samples per channel) of sweep `sweep` of acquisition
// `acquisition`; the same arguments always give the same bytes.
std::vector<std::uint8_t> synth_sweep_bytes(std::size_t bytes, double f_acq_hz, const SynthTone& tone, int acquisition,
                                            int sweep);

// Beat frequency of a static target at range_m for a triangle of t_sweep_s (7 GHz per half).
double beat_frequency_hz(double range_m, double t_sweep_s);

}  // namespace omni::test
