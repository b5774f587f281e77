// A whole bag file through BagReader (radar_io/bag/reader.hpp): the indexed path on an intact
// index, the record-by-record recovery reader otherwise, every wanted message read to the end.
#include <cstddef>
#include <cstdint>

#include "../fuzz_support.hpp"
#include "radar_io/bag/reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& path = omni::fuzz::write_input_file("bag", omni::fuzz::as_text(data, size), ".bag");
  try {
    omni::BagReader reader(path.string(), omni::BagOptions{});
    omni::BagMessage message;
    while (reader.next(message)) {
    }
    const double p = reader.progress();
    if (!(p >= 0.0 && p <= 1.0)) __builtin_trap();
  } catch (const omni::BagError&) {
  }
  return 0;
}
