#pragma once
// The configuration keys of BagOptions (section `bag`): each key's path, member, kind, range
// and help, written once; the YAML engine (radar_io/config) reads them, `octo_server --help`
// shows them.

#include "radar_io/bag/options.hpp"
#include "radar_io/core/option_keys.hpp"

namespace omni {

// Every key of BagOptions, paths relative to `bag.`, in help order.
const OptionKeys<BagOptions>& bag_option_keys();
// The rules between its keys (none).
const OptionRules<BagOptions>& bag_option_rules();
// Throws std::invalid_argument naming the key path ("bag.KEY: must be ...") unless every
// key is in its range and every rule holds.
void validate(const BagOptions& options);

}  // namespace omni
