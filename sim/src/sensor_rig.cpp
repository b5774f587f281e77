#include "sim/sensor_rig.hpp"

#include <cmath>
#include <stdexcept>

namespace omni {
namespace {

std::vector<RadarMount> true_mounts(const Scene& scene, const std::vector<RadarMount>& mapper) {
  if (mapper.empty()) throw std::invalid_argument("SensorRig: no radar mount given");
  if (scene.radar_mounts.empty()) {
    std::vector<RadarMount> mounts = mapper;
    if (scene.radar_mount) mounts[0] = *scene.radar_mount;
    return mounts;
  }
  if (scene.radar_mounts.size() != mapper.size()) {
    throw SceneError((scene.path.empty() ? scene.name : scene.path) + ": radar_mounts: lists " +
                     std::to_string(scene.radar_mounts.size()) +
                     " radars but the configuration "
                     "describes " +
                     std::to_string(mapper.size()) + " (two radars need geometry.mode two_sensor3d and radar.mount2)");
  }
  return scene.radar_mounts;
}

}  // namespace

SensorRig::SensorRig(const Scene& scene, const std::vector<RadarMount>& mapper_mounts, double sweep_period_s,
                     double duration_s)
    : mounts_(true_mounts(scene, mapper_mounts)), sweep_period_s_(sweep_period_s) {
  if (!(sweep_period_s > 0.0)) throw std::invalid_argument("SensorRig: sweep period must be > 0");
  if (!(duration_s >= 0.0)) throw std::invalid_argument("SensorRig: duration must be >= 0");
  const int n = sensor_count();
  for (int s = 0; s < n; ++s) {
    T_base_radar_.push_back(mounts_[index(s)].T_base_radar());
    const double first_s = s * (sweep_period_s / n);
    if (duration_s - first_s < 0.0) continue;  // the run ends before this radar's first sweep
    frame_count_ += static_cast<int>(std::floor((duration_s - first_s) / sweep_period_s + 1e-9)) + 1;
  }
}

SweepSlot SensorRig::slot(int frame_index) const {
  if (frame_index < 0 || frame_index >= frame_count_) {
    throw std::out_of_range("SensorRig::slot: frame " + std::to_string(frame_index) + " outside [0, " +
                            std::to_string(frame_count_) + ")");
  }
  // Radars with fewer sweeps are the last ones, so valid frames form a prefix of this order.
  const int n = sensor_count();
  const int sweep = frame_index / n;
  const int s = frame_index % n;
  return {s, sweep * sweep_period_s_ + s * (sweep_period_s_ / n)};
}

Vec3 radar_velocity_world_mps(const Trajectory& trajectory, const Iso3& T_base_radar, double t_s) {
  const Twist2 v = trajectory.velocity_at(t_s);
  const Vec3 lever_world = to_iso3(trajectory.at(t_s)).linear() * T_base_radar.translation();
  // v_radar = v_base + omega z x lever (+ the climb, which the level body shares everywhere)
  return Vec3(v.vx_mps - v.yaw_rate_rps * lever_world.y(), v.vy_mps + v.yaw_rate_rps * lever_world.x(), v.vz_mps);
}

}  // namespace omni
