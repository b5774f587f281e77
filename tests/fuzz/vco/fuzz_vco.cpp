// A VCO table file (radar_io/usb/vco.hpp) through load_vco_table, as usb.vco_table_file is read,
// then converted to DAC codes as the upload does: volts or a VcoTableError, nothing else.
#include <cstddef>
#include <cstdint>

#include "../fuzz_support.hpp"
#include "radar_io/usb/vco.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& path = omni::fuzz::write_input_file("vco", omni::fuzz::as_text(data, size), ".txt");
  try {
    const std::vector<double> volts = omni::usb::load_vco_table(path);
    const auto codes = omni::usb::vco_dac_codes(volts);  // load_vco_table checked what this checks
    if (codes.size() != volts.size()) __builtin_trap();
  } catch (const omni::usb::VcoTableError&) {
  }
  return 0;
}
