#include "radar_io/signal/simd_path.hpp"

#include <cstdlib>
#include <stdexcept>

#include "fast_kernels.hpp"

namespace omni {
namespace {

bool cpu_runs(SimdPath path) {
  switch (path) {
    case SimdPath::Portable:
      return true;
#if defined(OMNI_HAVE_X86_KERNELS)
    case SimdPath::Sse42:
      return __builtin_cpu_supports("sse4.2");
    case SimdPath::Avx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#endif
    default:
      return false;
  }
}

}  // namespace

const char* simd_path_name(SimdPath path) {
  switch (path) {
    case SimdPath::Auto:
      return "auto";
    case SimdPath::Portable:
      return "portable";
    case SimdPath::Sse42:
      return "sse42";
    case SimdPath::Avx2:
      return "avx2";
  }
  return "?";
}

std::optional<SimdPath> simd_path_from_name(const std::string& name) {
  for (SimdPath p : {SimdPath::Auto, SimdPath::Portable, SimdPath::Sse42, SimdPath::Avx2})
    if (name == simd_path_name(p)) return p;
  return std::nullopt;
}

std::vector<SimdPath> supported_simd_paths() {
  std::vector<SimdPath> out;
  for (SimdPath p : {SimdPath::Portable, SimdPath::Sse42, SimdPath::Avx2})
    if (cpu_runs(p)) out.push_back(p);
  return out;
}

SimdPath resolve_simd_path(SimdPath requested) {
  if (requested == SimdPath::Auto) {
    const char* env = std::getenv("RADAR_SIMD");
    if (env == nullptr || *env == '\0') return supported_simd_paths().back();
    const std::optional<SimdPath> named = simd_path_from_name(env);
    if (!named || !cpu_runs(*named))
      throw std::invalid_argument(std::string("RADAR_SIMD=") + env +
                                  ": not a path this CPU runs (portable, sse42, avx2 where supported, auto)");
    return resolve_simd_path(*named);
  }
  if (!cpu_runs(requested))
    throw std::invalid_argument(std::string("SIMD path ") + simd_path_name(requested) +
                                ": this CPU or build cannot run it");
  return requested;
}

namespace fast_kernels {

const Kernels& kernels_for(SimdPath concrete) {
  switch (resolve_simd_path(concrete)) {
#if defined(OMNI_HAVE_X86_KERNELS)
    case SimdPath::Sse42:
      return sse42_kernels();
    case SimdPath::Avx2:
      return avx2_kernels();
#endif
    default:
      return portable_kernels();
  }
}

}  // namespace fast_kernels
}  // namespace omni
