// A `--resume PREFIX.ot` file through load_map_ot (octo_server/export/map_resume.hpp): a map or a
// MapLoadError, nothing else.
#include <cstddef>
#include <cstdint>

#include "../fuzz_support.hpp"
#include "octo_server/export/map_resume.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& path = omni::fuzz::write_input_file("ot", omni::fuzz::as_text(data, size), ".ot");
  omni::MapOptions options;
  options.resolution_m = 0.1;  // the seeds' resolution (tests/fuzz/make_seeds.cpp)
  try {
    (void)omni::load_map_ot(path, options);
  } catch (const omni::MapLoadError&) {
  }
  return 0;
}
