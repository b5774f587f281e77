// The YAML configuration file through load_config (octo_server/config/loader.hpp), as
// `octo_server --config FILE` reads it: a valid file or a ConfigError, nothing else.
#include <cstddef>
#include <cstdint>

#include "../fuzz_support.hpp"
#include "octo_server/config/loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& path = omni::fuzz::write_input_file("config", omni::fuzz::as_text(data, size), ".yaml");
  try {
    (void)omni::load_config(path, {});
  } catch (const omni::ConfigError&) {
  }
  return 0;
}
