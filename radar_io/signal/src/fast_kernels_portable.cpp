// The fast range transform's inner loops, portable build (fast_kernels.hpp says which flags).
#define OMNI_FAST_KERNELS_NS portable
#define OMNI_FAST_KERNELS_PATH SimdPath::Portable
#include "fast_kernels_impl.hpp"

namespace omni::fast_kernels {
const Kernels& portable_kernels() {
  return portable::kernels();
}
}  // namespace omni::fast_kernels
