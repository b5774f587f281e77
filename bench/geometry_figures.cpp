// Figures of the reprojection geometry (cone_projection) at the demo settings: 2.5 cm voxels,
// FOV +-80 deg azimuth, +-15 deg elevation, range bins of the default RIC60A sweep up to 4 m.
#include <random>
#include <vector>

#include "bench_figures.hpp"
#include "cone_projection/free_space.hpp"
#include "cone_projection/ring3d.hpp"
#include "radar_io/core/types.hpp"

namespace omni::bench {
namespace {

constexpr double kResolution_m = 0.025;
constexpr double kDeg = M_PI / 180.0;

// A left-looking radar on a drone flying +x at 1.5 m: detections over 0.3-4 m and alpha 5-175 deg.
std::vector<Detection> ring_detections() {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> range(0.3, 4.0), alpha(5.0, 175.0);
  std::vector<Detection> out(512);
  for (Detection& d : out) {
    d.range_m = range(rng);
    d.ratio = std::cos(alpha(rng) * kDeg);
    d.p_world_radar = Vec3(0.0, 0.0, 1.5);
    d.q_world_radar = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
    d.v_dir_world = Vec3::UnitX();
  }
  return out;
}

}  // namespace

// Hit voxel updates (distinct voxels of the visible rim, weighted) produced per second by
// project_ring3d: circle, exact FOV clip, exact voxel traversal.
double ring3d_updates_per_s() {
  const std::vector<Detection> detections = ring_detections();
  const ProjectionOptions options;
  long updates = 0, calls = 0;
  std::size_t i = 0;
  const double s = seconds_per_call([&] {
    updates +=
        static_cast<long>(project_ring3d(detections[i++ % detections.size()], options, kResolution_m).voxels.size());
    ++calls;
  });
  return static_cast<double>(updates) / static_cast<double>(calls) / s;
}

// Miss voxel updates per second from a 3D shell stencil (the ring3d / two_sensor3d free space,
// default sample step) for a scan whose range line holds four peaks.
double free_space_updates_per_s() {
  const ProjectionOptions options;
  const RadarParams radar;
  const int n_bins = radar.n_range_bins();
  const FreeSpaceStencil stencil = build_free_space_stencil(
      FreeSpaceShape::Shell3d, kResolution_m, radar.range_resolution_m(), n_bins, 0.30, options.fov_azimuth_deg,
      options.fov_elevation_deg, options.free_space_shell_step_voxels);
  std::vector<Peak> peaks(4);
  for (std::size_t k = 0; k < peaks.size(); ++k) {
    peaks[k].range_m = 0.7 + 0.8 * static_cast<double>(k);
    peaks[k].fwhm_m = 0.04;
  }
  const std::vector<bool> occupied =
      occupied_bins(peaks, n_bins, radar.range_resolution_m(), options.free_space_peak_margin_m);
  long updates = 0, calls = 0;
  const double s = seconds_per_call(
      [&] {
        Iso3 T = Iso3::Identity();  // the radar moves 2 cm per scan, so the grid alignment varies
        T.translation() = Vec3(0.02 * static_cast<double>(calls % 50), 0.0, 1.5);
        T.linear() = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
        updates += static_cast<long>(free_space_misses(stencil, T, occupied, options.free_space_weight).size());
        ++calls;
      },
      1);
  return static_cast<double>(updates) / static_cast<double>(calls) / s;
}

}  // namespace omni::bench
