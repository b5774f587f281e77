#pragma once
// The robot's path as the viewer draws it: the base poses of the frames mapped, thinned to what a
// picture needs and bounded in memory however long the run.

#include <cstddef>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "radar_io/core/types.hpp"

namespace omni {

struct PathPose {
  double stamp_s = 0.0;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;  // base origin, world frame
  double yaw_rad = 0.0;                    // heading of the base's x axis about world z
};

class PosePath {
 public:
  // Keeps a pose when the base moved min_step_m or turned min_turn_rad since the last one kept;
  // when max_poses are kept, every second one is dropped and the steps are doubled.
  explicit PosePath(double min_step_m = 0.02, double min_turn_rad = 0.035, std::size_t max_poses = 20000);

  // Adds the pose of one mapped frame (the latest pose always replaces a last one not kept).
  void add(double stamp_s, const Iso3& T_world_base);
  const std::vector<PathPose>& poses() const { return poses_; }
  // Forgets every pose (the steps back to those given to the constructor).
  void clear();
  // The body of GET /path.json: {"frame": "world", "fields": ["stamp_s", "x_m", "y_m", "z_m",
  // "yaw_rad"], "count": N, "poses": [[...], ...]}; the last pose is the latest frame's.
  nlohmann::json to_json() const;

 private:
  double first_step_m_, first_turn_rad_;  // as constructed
  double min_step_m_, min_turn_rad_;
  std::size_t max_poses_;
  std::vector<PathPose> poses_;
  bool last_is_kept_ = true;  // false: the last pose only stands for the latest frame
};

}  // namespace omni
