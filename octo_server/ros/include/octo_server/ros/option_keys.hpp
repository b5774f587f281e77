#pragma once
// The configuration keys of RosOptions (section `ros`): each key's path, member, kind, range and
// help, written once; the YAML engine (radar_io/config) reads them, `octo_server --help` shows them.
// Header-only: octo_config composes this table, octo_ros (which links roscpp) uses the options.

#include "octo_server/ros/options.hpp"
#include "radar_io/core/option_key_builders.hpp"
#include "radar_io/core/option_keys.hpp"
#include "radar_io/core/option_rules.hpp"

namespace omni {

// Every key of RosOptions, paths relative to `ros.`, in help order.
inline const OptionKeys<RosOptions>& ros_option_keys() {
  static const OptionKeys<RosOptions> table = {
      keys::number<RosOptions>("publish_rate_hz", OMNI_KEY_FIELD(publish_rate_hz), key_range::closed(0.1, 100),
                               "ros: the map topics are published at most this often, when the map changed (Hz)"),
      keys::number<RosOptions>("tf_timeout_s", OMNI_KEY_FIELD(tf_timeout_s), key_range::closed(0, 60),
                               "ros: longest a sweep waits for the transforms at its stamp (s, wall time)"),
      keys::number<RosOptions>("flush_idle_s", OMNI_KEY_FIELD(flush_idle_s), key_range::closed(0, 3600),
                               "ros: the pipeline is flushed after this long without radar messages (s; 0: never)"),
      keys::text<RosOptions>("base_frame", OMNI_KEY_FIELD(base_frame),
                             "ros: the robot's base frame, child of bag.odom_frame (odometry, tf)"),
      keys::text<RosOptions>("radar_frame", OMNI_KEY_FIELD(radar_frame),
                             "ros: the radar's tf frame; when base_frame -> it is published it replaces "
                             "radar.mount (\"\": always radar.mount)"),
  };
  return table;
}

// The rules between its keys (none).
inline const OptionRules<RosOptions>& ros_option_rules() {
  static const OptionRules<RosOptions> rules = {};
  return rules;
}

// Throws std::invalid_argument naming the key path ("ros.KEY: must be ...") unless every key is in
// its range.
inline void validate(const RosOptions& options) {
  keys::check_options(options, ros_option_keys(), ros_option_rules(), "ros.");
}

}  // namespace omni
