#include "cone_projection/sensor_window.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace omni {

SensorWindow fov_window(double fov_azimuth_deg, double fov_elevation_deg) {
  if (!(fov_azimuth_deg > 0.0 && fov_azimuth_deg <= 180.0)) {
    throw std::invalid_argument("fov_azimuth_deg must lie in (0, 180], got " + std::to_string(fov_azimuth_deg));
  }
  if (!(fov_elevation_deg > 0.0 && fov_elevation_deg <= 90.0)) {
    throw std::invalid_argument("fov_elevation_deg must lie in (0, 90], got " + std::to_string(fov_elevation_deg));
  }
  const double az = fov_azimuth_deg * M_PI / 180.0;
  const double el = fov_elevation_deg * M_PI / 180.0;
  return {-az, az, -el, el};
}

SensorWindow narrow_by_doa(const SensorWindow& window, std::optional<double> azimuth_doa_rad,
                           std::optional<double> elevation_doa_rad, double tolerance_rad) {
  SensorWindow w = window;
  if (azimuth_doa_rad) {
    w.az_min_rad = std::max(w.az_min_rad, std::max(-M_PI, *azimuth_doa_rad - tolerance_rad));
    w.az_max_rad = std::min(w.az_max_rad, std::min(M_PI, *azimuth_doa_rad + tolerance_rad));
  }
  if (elevation_doa_rad) {
    w.el_min_rad = std::max(w.el_min_rad, std::max(-M_PI / 2, *elevation_doa_rad - tolerance_rad));
    w.el_max_rad = std::min(w.el_max_rad, std::min(M_PI / 2, *elevation_doa_rad + tolerance_rad));
  }
  return w;
}

double azimuth_of(const Vec3& d_radar) {
  if (d_radar.x() == 0.0 && d_radar.y() == 0.0) return 0.0;
  return std::atan2(d_radar.y(), d_radar.x());
}

double elevation_of(const Vec3& d_radar) {
  return std::atan2(d_radar.z(), d_radar.head<2>().norm());
}

bool in_window(const Vec3& d_radar, const SensorWindow& window) {
  const double el = elevation_of(d_radar);
  if (el < window.el_min_rad || el > window.el_max_rad) return false;
  if (window.full_azimuth()) return window.az_min_rad <= window.az_max_rad;
  const double az = azimuth_of(d_radar);
  return az >= window.az_min_rad && az <= window.az_max_rad;
}

}  // namespace omni
