#pragma once
// The configuration keys of DopplerOptions (section `doppler`): each key's path, member, kind, range
// and help, written once; the YAML engine (radar_io/config) reads them, `octo_server --help`
// shows them.

#include "doppler/options.hpp"
#include "radar_io/core/option_keys.hpp"

namespace omni {

// Every key of DopplerOptions, paths relative to `doppler.`, in help order.
const OptionKeys<DopplerOptions>& doppler_option_keys();
// The rules between its keys (none).
const OptionRules<DopplerOptions>& doppler_option_rules();
// Throws std::invalid_argument naming the key path ("doppler.KEY: must be ...") unless every
// key is in its range and every rule holds.
void validate(const DopplerOptions& options);

}  // namespace omni
