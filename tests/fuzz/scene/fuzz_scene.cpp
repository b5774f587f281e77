// Simulator scene files (sim/scene.hpp) through load_scene, as `sim:FILE` reads them: a scene
// or a SceneError, nothing else.
#include <cstddef>
#include <cstdint>

#include "../fuzz_support.hpp"
#include "sim/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& path = omni::fuzz::write_input_file("scene", omni::fuzz::as_text(data, size), ".yaml");
  try {
    (void)omni::load_scene(path.string());
  } catch (const omni::SceneError&) {
  }
  return 0;
}
