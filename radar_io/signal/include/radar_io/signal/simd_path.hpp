#pragma once
// The instruction-set paths of the fast range transform's inner loops (radar_io/signal/range_fft_fast.hpp):
// portable C++ (the reference, any CPU), SSE4.2 and AVX2 (+FMA), each built in its own
// translation unit and chosen at run time by what the CPU has (no -march=native in the build).

#include <optional>
#include <string>
#include <vector>

namespace omni {

// Auto: the best path this CPU runs, unless the environment variable RADAR_SIMD names one
// (portable, sse42, avx2; how tests and users force the reference).
enum class SimdPath { Auto, Portable, Sse42, Avx2 };

// "auto", "portable", "sse42", "avx2".
const char* simd_path_name(SimdPath path);
// The path of that name, nullopt for any other string.
std::optional<SimdPath> simd_path_from_name(const std::string& name);
// The concrete paths this build has and this CPU can run, portable first, best last.
std::vector<SimdPath> supported_simd_paths();
// The concrete path `requested` runs on: Auto resolves as above (RADAR_SIMD naming an unknown or
// unsupported path is std::invalid_argument naming the variable); a concrete path this CPU or
// build cannot run is std::invalid_argument naming it.
SimdPath resolve_simd_path(SimdPath requested);

}  // namespace omni
