// The fast range transform's inner loops, sse42 build (fast_kernels.hpp says which flags).
#define OMNI_FAST_KERNELS_NS sse42
#define OMNI_FAST_KERNELS_PATH SimdPath::Sse42
#include "fast_kernels_impl.hpp"

namespace omni::fast_kernels {
const Kernels& sse42_kernels() {
  return sse42::kernels();
}
}  // namespace omni::fast_kernels
