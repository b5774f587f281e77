#pragma once
// The radars on one simulated body: their true mounts and the time-multiplexed sweep schedule.
//
// Schedule: N radars share the sweep period P. Sweep i of radar s starts at
//   t = i * P + s * P / N,
// so the radars take turns (radar 1 of two sweeps half a period after radar 0, as two FMCW
// radars in one band must so as not to interfere when t_sweep <= P / N) and frames come in
// strictly increasing time order: sensor 0, 1, ..., N-1, 0, 1, ... Each radar sweeps while
// t <= the trajectory's duration. With one radar this is the single-sensor schedule t = i * P.

#include <string>
#include <vector>

#include "radar_io/core/mount.hpp"
#include "sim/scene.hpp"
#include "sim/trajectory.hpp"

namespace omni {

// One sweep of the schedule.
struct SweepSlot {
  int sensor_index = 0;
  double t_s = 0.0;
};

class SensorRig {
 public:
  // The TRUE mounts: scene.radar_mounts when given (it must list as many mounts as
  // mapper_mounts, the configuration's belief, holds: SceneError otherwise), else mapper_mounts
  // with mount 0 replaced by scene.radar_mount when set. Throws std::invalid_argument when
  // mapper_mounts is empty, sweep_period_s <= 0 or duration_s < 0.
  SensorRig(const Scene& scene, const std::vector<RadarMount>& mapper_mounts, double sweep_period_s, double duration_s);

  int sensor_count() const { return static_cast<int>(mounts_.size()); }
  // Frames of the whole run, all sensors together.
  int frame_count() const { return frame_count_; }
  // The frame_index-th sweep in time order (0 <= frame_index < frame_count()).
  SweepSlot slot(int frame_index) const;
  const RadarMount& mount(int sensor_index) const { return mounts_.at(index(sensor_index)); }
  const Iso3& T_base_radar(int sensor_index) const { return T_base_radar_.at(index(sensor_index)); }

 private:
  static std::size_t index(int sensor_index) { return static_cast<std::size_t>(sensor_index); }

  std::vector<RadarMount> mounts_;
  std::vector<Iso3> T_base_radar_;
  double sweep_period_s_ = 0.0;
  int frame_count_ = 0;
};

// World velocity of a radar with lever arm T_base_radar on the body driving `trajectory`, at
// t_s: v_base + yaw_rate z x lever + vz z.
Vec3 radar_velocity_world_mps(const Trajectory& trajectory, const Iso3& T_base_radar, double t_s);

}  // namespace omni
