#pragma once
// The configuration keys of RadarParams (section `radar`) and RadarMount (a mount map: the
// application's radar.mount / radar.mount2, a scene's radar_mount / radar_mounts[i]): each key's
// path, member, kind, range and help, written once.

#include "radar_io/core/mount.hpp"
#include "radar_io/core/option_keys.hpp"
#include "radar_io/core/types.hpp"

namespace omni {

// Every key of RadarParams, paths relative to `radar.`, in help order.
const OptionKeys<RadarParams>& radar_params_option_keys();
// The rules between its keys (Rx spacing below half the wavelength).
const OptionRules<RadarParams>& radar_params_option_rules();
// Throws std::invalid_argument naming the key path ("radar.KEY: ...") unless every key is in its
// range and every rule holds.
void validate(const RadarParams& params);

// Every key of RadarMount (x, y, z, roll_deg, pitch_deg, yaw_deg, inverted), in help order.
const OptionKeys<RadarMount>& radar_mount_option_keys();
// Throws std::invalid_argument naming the key path ("radar.mount.KEY: ...") unless every key is
// in its range.
void validate(const RadarMount& mount);

}  // namespace omni
