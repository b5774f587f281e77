#pragma once
// The configuration keys of MapOptions (section `map`): each key's path, member, kind, range
// and help, written once; the YAML engine (radar_io/config) reads them, `octo_server --help`
// shows them.

#include "octo_server/map/options.hpp"
#include "radar_io/core/option_keys.hpp"

namespace omni {

// Every key of MapOptions, paths relative to `map.`, in help order.
const OptionKeys<MapOptions>& map_option_keys();
// The rules between its keys.
const OptionRules<MapOptions>& map_option_rules();
// Throws std::invalid_argument naming the key path ("map.KEY: must be ...") unless every
// key is in its range and every rule holds.
void validate(const MapOptions& options);

}  // namespace omni
