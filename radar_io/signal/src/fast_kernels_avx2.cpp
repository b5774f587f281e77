// The fast range transform's inner loops, avx2 build (fast_kernels.hpp says which flags).
#define OMNI_FAST_KERNELS_NS avx2
#define OMNI_FAST_KERNELS_PATH SimdPath::Avx2
#include "fast_kernels_impl.hpp"

namespace omni::fast_kernels {
const Kernels& avx2_kernels() {
  return avx2::kernels();
}
}  // namespace omni::fast_kernels
