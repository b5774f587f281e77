#pragma once
// Where a single strong reflector is, from the ranges at which a radar saw it while it turned on
// the spot on a lever arm (radar_calibrate, thesis 4.7.5).

#include <vector>

#include "radar_io/core/types.hpp"

namespace omni {

// One sweep of the turn: where the radar was, where it looked, and the reflector's echo.
struct ReflectorSighting {
  Vec2 p_xy_world = Vec2::Zero();  // radar position (world, m)
  double boresight_rad = 0.0;      // boresight heading (world)
  double range_m = 0.0;            // range of the reflector's echo
  double peak = 0.0;               // its magnitude (any unit; only ratios are used)
};

// The reflector's position (world, m): least squares |p - p_k| = R_k over the sightings of the
// main lobe (peak >= half the strongest), Gauss-Newton from the strongest sighting's line of
// sight. The radar sits on a lever arm, so its positions circle the rotation centre and the
// ranges trilaterate the reflector; where they do not pin it (radar on the axis, all positions
// alike) the strongest sighting's line of sight is kept. `sightings` must not be empty.
Vec2 locate_reflector(const std::vector<ReflectorSighting>& sightings);

}  // namespace omni
