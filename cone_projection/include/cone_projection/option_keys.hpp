#pragma once
// The configuration keys of ProjectionOptions (section `geometry`): each key's path, member, kind, range
// and help, written once; the YAML engine (radar_io/config) reads them, `octo_server --help`
// shows them.

#include "cone_projection/options.hpp"
#include "radar_io/core/option_keys.hpp"

namespace omni {

// Every key of ProjectionOptions, paths relative to `geometry.`, in help order.
const OptionKeys<ProjectionOptions>& projection_option_keys();
// The rules between its keys (none).
const OptionRules<ProjectionOptions>& projection_option_rules();
// Throws std::invalid_argument naming the key path ("geometry.KEY: must be ...") unless every
// key is in its range and every rule holds.
void validate(const ProjectionOptions& options);

}  // namespace omni
