#pragma once
// The configuration keys of OfflineOptions (section `offline`): path, member, kind, range and
// help, written once. Header-only: octo_run depends on octo_config, which composes this table.

#include "octo_server/run/offline_options.hpp"
#include "radar_io/core/option_key_builders.hpp"
#include "radar_io/core/option_keys.hpp"
#include "radar_io/core/option_rules.hpp"

namespace omni {

// Every key of OfflineOptions, paths relative to `offline.`, in help order.
inline const OptionKeys<OfflineOptions>& offline_option_keys() {
  static const OptionKeys<OfflineOptions> table = {
      keys::integer<OfflineOptions>("threads", OMNI_KEY_FIELD(threads), 1, 2,
                                    "offline runs: 2 reads and transforms the source on its own thread ahead of the "
                                    "mapping (the same map), 1 does both on one"),
      keys::integer<OfflineOptions>("queue_frames", OMNI_KEY_FIELD(queue_frames), 1, 1000000,
                                    "offline runs with 2 threads: frames read ahead of the mapping at most"),
  };
  return table;
}

// The rules between its keys (none).
inline const OptionRules<OfflineOptions>& offline_option_rules() {
  static const OptionRules<OfflineOptions> rules = {};
  return rules;
}

// Throws std::invalid_argument naming the key path ("offline.KEY: must be ...") unless every key
// is in its range.
inline void validate(const OfflineOptions& options) {
  keys::check_options(options, offline_option_keys(), offline_option_rules(), "offline.");
}

}  // namespace omni
