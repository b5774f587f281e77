#pragma once
// The configuration keys of LiveOptions (section `live`): each key's path, member, kind, range
// and help, written once; the YAML engine (radar_io/config) reads them, `octo_server --help`
// shows them. Header-only: octo_live depends on octo_config, which composes this table.

#include "octo_server/live/options.hpp"
#include "radar_io/core/option_key_builders.hpp"
#include "radar_io/core/option_keys.hpp"
#include "radar_io/core/option_rules.hpp"

namespace omni {

// Every key of LiveOptions, paths relative to `live.`, in help order.
inline const OptionKeys<LiveOptions>& live_option_keys();
// The rules between its keys (none).
inline const OptionRules<LiveOptions>& live_option_rules();
// Throws std::invalid_argument naming the key path ("live.KEY: must be ...") unless every
// key is in its range and every rule holds.
inline void validate(const LiveOptions& options);

inline const OptionKeys<LiveOptions>& live_option_keys() {
  static const OptionKeys<LiveOptions> table = {
      keys::integer<LiveOptions>(
          "queue_frames", OMNI_KEY_FIELD(queue_frames), 1, 1000000,
          "live: whole frames queued between source and mapping; when full the oldest are dropped"),
      keys::integer<LiveOptions>(
          "wake_batch_frames", OMNI_KEY_FIELD(wake_batch_frames), 1, 4096,
          "live: the idle mapping thread wakes for this many queued frames (or after live.wake_hold_ms)"),
      keys::number<LiveOptions>("wake_hold_ms", OMNI_KEY_FIELD(wake_hold_ms), key_range::closed(0, 100),
                                "live: longest a frame waits for its batch before the mapping thread wakes (ms)"),
      keys::number<LiveOptions>("autosave_s", OMNI_KEY_FIELD(autosave_s), key_range::at_least(0),
                                "live: save the map every this many seconds while it changes (s), 0 = never"),
      keys::number<LiveOptions>("pose_max_gap_s", OMNI_KEY_FIELD(pose_match.max_gap_s), key_range::above(0),
                                "live: poses further apart are not interpolated between; such sweeps are dropped (s)"),
      keys::number<LiveOptions>("pose_wait_s", OMNI_KEY_FIELD(pose_match.wait_s), key_range::at_least(0),
                                "live: how long a sweep waits for a pose at or after its stamp (s)"),
      keys::number<LiveOptions>("link_timeout_s", OMNI_KEY_FIELD(link_timeout_s), key_range::at_least(0),
                                "live: a tcp: link silent this long is taken as lost (half-open) and reconnected (s), "
                                "0 = never"),
  };
  return table;
}

inline const OptionRules<LiveOptions>& live_option_rules() {
  static const OptionRules<LiveOptions> rules = {};
  return rules;
}

inline void validate(const LiveOptions& options) {
  keys::check_options(options, live_option_keys(), live_option_rules(), "live.");
}

}  // namespace omni
