#pragma once
// The configuration keys of RangeFftOptions (section `radar`): each key's path, member, kind, range
// and help, written once; the YAML engine (radar_io/config) reads them, `octo_server --help`
// shows them.

#include "radar_io/core/option_keys.hpp"
#include "radar_io/signal/range_processor.hpp"

namespace omni {

// Every key of RangeFftOptions, paths relative to `radar.`, in help order.
const OptionKeys<RangeFftOptions>& range_fft_option_keys();
// The rules between its keys (none).
const OptionRules<RangeFftOptions>& range_fft_option_rules();
// Throws std::invalid_argument naming the key path ("radar.KEY: must be ...") unless every
// key is in its range and every rule holds.
void validate(const RangeFftOptions& options);

}  // namespace omni
