#pragma once
// Plain value types shared by every stage (radar_io -> doppler -> cone_projection -> octo_server).
// Frames follow REP 103/105: x forward, y left, z up; world = map frame.

#include <Eigen/Geometry>
#include <chrono>
#include <complex>
#include <optional>
#include <vector>

namespace omni {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Iso3 = Eigen::Isometry3d;
using cfloat = std::complex<float>;

inline constexpr double kSpeedOfLight_mps = 299792458.0;

// Sensor constants (docs/frames-and-signs.md#sensor-constants) and the per-run sweep settings.
struct RadarParams {
  double sample_rate_hz = 25.0e6;
  double bandwidth_hz = 7.0e9;    // per half sweep
  double carrier_hz = 60.0e9;     // lambda = c / carrier
  double rx_spacing_m = 1.16e-3;  // Rx2 sits this far along the sensor's +y
  double t_sweep_s = 5.0e-3;      // whole triangle (rising + falling half)
  double max_range_m = 4.0;       // range bins kept up to here

  double wavelength_m() const { return kSpeedOfLight_mps / carrier_hz; }
  // Range per FFT bin of a full half sweep: c / (2 B).
  double range_resolution_m() const { return kSpeedOfLight_mps / (2.0 * bandwidth_hz); }
  // Number of range bins kept: bins 0 .. n-1 lie at k * range_resolution_m().
  int n_range_bins() const { return static_cast<int>(max_range_m / range_resolution_m()) + 1; }
};

// Complex range profiles of one sweep: bin k lies at range k * bin_m. A tone of complex amplitude
// A volts shows as a peak of magnitude |A| (spectra are normalised by the window sum).
// The rising half holds f_R - f_D, the falling half f_R + f_D (read at negative frequency).
// Third receiver (thesis figure 3.3b, simulator option sim.receivers = 3): Rx3 sits rx_spacing_m
// along the sensor's +z, so arg(S1 conj(S3)) = 2 pi d sin(elevation) / lambda with elevation
// positive towards the sensor's +z (as arg(S1 conj(S2)) = 2 pi d u_y / lambda for Rx2, u_y the
// line of sight's direction cosine along +y).
struct RangeProfile {
  double bin_m = 0.0;
  std::vector<cfloat> rx1_up, rx2_up, rx1_down, rx2_down;
  std::vector<cfloat> rx3_up, rx3_down;  // empty unless the sensor has a third receiver

  int size() const { return static_cast<int>(rx1_up.size()); }
};

// One sweep with the robot pose at its stamp: T_world_base from odometry (and map -> odom
// correction where the source has one). The radar pose is T_world_base * T_base_radar.
struct Frame {
  double stamp_s = 0.0;
  Iso3 T_world_base = Iso3::Identity();
  RangeProfile profile;
  int sensor_index = 0;  // which radar of a multi-sensor body (two_sensor3d); 0 otherwise
  // Live sources: when the sweep's data reached this host (the live server's latency is
  // measured from here, so it includes decoding and waiting for a pose). Unset otherwise.
  std::optional<std::chrono::steady_clock::time_point> received_at;
};

}  // namespace omni
