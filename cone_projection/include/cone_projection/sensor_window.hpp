#pragma once
// The angular window a sensor can see, in its own frame (boresight +x, +y left, +z up):
// azimuth = atan2(y, x), elevation = atan2(z, hypot(x, y)). The field of view is the window
// |azimuth| <= fov_azimuth, |elevation| <= fov_elevation; a DOA measurement narrows it.

#include <optional>

#include "radar_io/core/types.hpp"

namespace omni {

struct SensorWindow {
  double az_min_rad = -M_PI, az_max_rad = M_PI;          // within [-pi, pi]
  double el_min_rad = -M_PI / 2, el_max_rad = M_PI / 2;  // within [-pi/2, pi/2]

  // True when the window has no azimuth limit (covers the whole circle).
  bool full_azimuth() const { return az_min_rad <= -M_PI && az_max_rad >= M_PI; }
};

// The field of view: half-angles in degrees about the boresight. Throws std::invalid_argument
// unless 0 < fov_azimuth_deg <= 180 and 0 < fov_elevation_deg <= 90.
SensorWindow fov_window(double fov_azimuth_deg, double fov_elevation_deg);

// `window` intersected with measured DOA angles +- tolerance (radians, in the sensor frame; an
// inverted mount's roll is already part of that frame). An empty intersection gives an empty
// window (min > max), which contains nothing.
SensorWindow narrow_by_doa(const SensorWindow& window, std::optional<double> azimuth_doa_rad,
                           std::optional<double> elevation_doa_rad, double tolerance_rad);

// Azimuth and elevation of a direction in the sensor frame (azimuth 0 for a vertical direction).
double azimuth_of(const Vec3& d_radar);
double elevation_of(const Vec3& d_radar);

// True when the direction d_radar (any length > 0, sensor frame) lies inside the window.
bool in_window(const Vec3& d_radar, const SensorWindow& window);

}  // namespace omni
