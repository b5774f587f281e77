#pragma once
// The configuration keys of SimOptions (section `sim`): each key's path, member, kind, range
// and help, written once; the YAML engine (radar_io/config) reads them, `octo_server --help`
// shows them.

#include "radar_io/core/option_keys.hpp"
#include "sim/options.hpp"

namespace omni {

// Every key of SimOptions, paths relative to `sim.`, in help order.
const OptionKeys<SimOptions>& sim_option_keys();
// The rules between its keys (none).
const OptionRules<SimOptions>& sim_option_rules();
// Throws std::invalid_argument naming the key path ("sim.KEY: must be ...") unless every
// key is in its range and every rule holds.
void validate(const SimOptions& options);

}  // namespace omni
