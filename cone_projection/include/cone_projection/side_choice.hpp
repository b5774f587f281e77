#pragma once
// Left or right of the path from the direction of arrival (thesis 3.3, 4.7.1; contract 5-6).

#include "doppler/range_line.hpp"

namespace omni {

enum class PathSide { Unknown = 0, Left = 1, Right = -1 };

// The two mirror candidates at +-alpha from the radar's horizontal velocity are compared with
// the bearing the DOA implies (the boresight turned by theta in the sensor frame, which also
// covers squinted and inverted mounts). The side whose candidate lies closer to that bearing
// wins when the two differ by at least `min_separation_deg` of angle to the bearing; without a
// DOA estimate, or when the candidates are equally close, the side is Unknown.
PathSide choose_side(const Detection& detection, double min_separation_deg);

}  // namespace omni
