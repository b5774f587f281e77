#include "radar_io/signal/option_keys.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "radar_io/core/option_key_builders.hpp"
#include "radar_io/core/option_rules.hpp"

namespace omni {

const OptionKeys<RangeFftOptions>& range_fft_option_keys() {
  static const OptionKeys<RangeFftOptions> table = {
      keys::choice<RangeFftOptions, RangeFftMode>(
          "range_fft", OMNI_KEY_FIELD(mode), {{"fast", RangeFftMode::Fast}, {"full", RangeFftMode::Full}},
          "packed echoes -> range profiles: fast (decimate the bits, short FFT) or full (reference: full-length FFT)"),
      keys::choice<RangeFftOptions, SimdPath>(
          "range_fft_simd", OMNI_KEY_FIELD(simd),
          {{"auto", SimdPath::Auto},
           {"portable", SimdPath::Portable},
           {"sse42", SimdPath::Sse42},
           {"avx2", SimdPath::Avx2}},
          "instruction set of the fast transform: auto (the best this CPU has; env RADAR_SIMD overrides), portable "
          "(the reference), sse42, avx2"),
  };
  return table;
}

const OptionRules<RangeFftOptions>& range_fft_option_rules() {
  static const OptionRules<RangeFftOptions> rules = {};
  return rules;
}

void validate(const RangeFftOptions& options) {
  keys::check_options(options, range_fft_option_keys(), range_fft_option_rules(), "radar.");
  const std::vector<SimdPath> paths = supported_simd_paths();
  if (options.simd != SimdPath::Auto && std::find(paths.begin(), paths.end(), options.simd) == paths.end())
    throw std::invalid_argument(std::string("radar.range_fft_simd: ") + simd_path_name(options.simd) +
                                " is not an instruction set this CPU runs (use auto or portable)");
}

}  // namespace omni
