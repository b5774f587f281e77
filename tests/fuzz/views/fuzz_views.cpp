// PREFIX_views.bin read back on `--resume` (octo_server/export/hit_views_file.hpp): the map
// gains the directions or, on a HitViewsError, is unchanged.
#include <cstddef>
#include <cstdint>

#include "../fuzz_support.hpp"
#include "octo_server/export/hit_views_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // One map, emptied before each input (building an OcTree costs more than reading the file).
  static omni::RadarMap map{omni::MapOptions{}};
  map.clear();
  try {
    omni::load_hit_views(omni::fuzz::as_text(data, size), "fuzz_views.bin", map);
  } catch (const omni::HitViewsError&) {
    if (!map.all_hit_views().empty()) __builtin_trap();  // "the map is unchanged then"
  }
  return 0;
}
