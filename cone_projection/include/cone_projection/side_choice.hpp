#pragma once
// Left or right of the path from the direction of arrival (thesis 3.3, 4.7.1; docs/frames-and-signs.md#direction-of-arrival).

#include <optional>

#include "doppler/range_line.hpp"

namespace omni {

enum class PathSide { Unknown = 0, Left = 1, Right = -1 };

// The two mirror candidates at +-alpha from the radar's horizontal velocity are compared with
// the bearing the DOA implies (the boresight turned by theta in the sensor frame, which also
// covers squinted and inverted mounts). The side whose candidate lies closer to that bearing
// wins when the two differ by at least `min_separation_deg` of angle to the bearing; without a
// DOA estimate, or when the candidates are equally close, the side is Unknown.
PathSide choose_side(const Detection& detection, double min_separation_deg);

// Angle (radians) between the mirror candidate on `side` (+-alpha from the horizontal velocity)
// and the bearing the DOA implies, both horizontal. Nullopt without a DOA estimate, for an
// Unknown side or without horizontal motion. A large value means the Doppler angle and the
// DOA disagree: one of them (or the track) is wrong.
std::optional<double> doa_mismatch_rad(const Detection& detection, PathSide side);

}  // namespace omni
