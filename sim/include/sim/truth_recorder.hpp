#pragma once
// Accumulates the simulator's GroundTruth while sweeps are rendered.

#include <cstdint>
#include <optional>
#include <unordered_set>
#include <vector>

#include "radar_io/core/ground_truth.hpp"

namespace omni {

class TruthRecorder {
 public:
  // `path_step_m` / `path_step_deg`: the radar path keeps a pose at least this often.
  TruthRecorder(std::vector<TruthObject> objects, double surface_cell_m, double path_step_m = 0.01,
                double path_step_deg = 1.0);

  // A surface point (world xy) that gave an echo above the noise floor; kept once per cell.
  void add_seen_surface(const Vec2& p_world_xy);
  // The same for a 3D point: its xy as above, and the point itself once per cube.
  void add_seen_surface(const Vec3& p_world);
  // The next true radar pose in time order, sampled finer than the path steps. Kept poses are
  // at most one step apart; the first one is always kept.
  void add_radar_pose(const Iso3& T_world_radar) { add_radar_pose(0, T_world_radar); }
  // The same for the sensor `sensor_index` (>= 0) of a multi-sensor body: each sensor's path is
  // thinned on its own (radar_paths[sensor_index]); sensor 0's is also radar_path.
  void add_radar_pose(int sensor_index, const Iso3& T_world_radar);
  // Keeps the last pose fed of every sensor. Idempotent.
  void finish();

  const GroundTruth& truth() const { return truth_; }

 private:
  bool exceeds_step(const Iso3& from, const Iso3& to) const;
  void keep(std::size_t sensor, const Iso3& T_world_radar);  // appends to the sensor's path

  GroundTruth truth_;
  std::unordered_set<std::uint64_t> cells_;
  std::unordered_set<std::uint64_t> cubes_;
  double path_step_m_;
  double path_step_rad_;
  std::vector<std::optional<Iso3>> pending_;  // per sensor: the latest pose fed, not yet kept
};

}  // namespace omni
