#include "octo_server/viewer/pose_path.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace omni {
namespace {

double turn_between(double a_rad, double b_rad) {
  return std::abs(std::remainder(a_rad - b_rad, 2.0 * M_PI));
}

}  // namespace

PosePath::PosePath(double min_step_m, double min_turn_rad, std::size_t max_poses)
    : first_step_m_(min_step_m),
      first_turn_rad_(min_turn_rad),
      min_step_m_(min_step_m),
      min_turn_rad_(min_turn_rad),
      max_poses_(max_poses < 4 ? 4 : max_poses) {}

void PosePath::clear() {
  poses_.clear();
  min_step_m_ = first_step_m_;
  min_turn_rad_ = first_turn_rad_;
  last_is_kept_ = true;
}

void PosePath::add(double stamp_s, const Iso3& T_world_base) {
  const Vec3 t = T_world_base.translation();
  const Vec3 x_axis = T_world_base.linear().col(0);
  const PathPose p{stamp_s, t.x(), t.y(), t.z(), std::atan2(x_axis.y(), x_axis.x())};
  if (!last_is_kept_) poses_.pop_back();
  // The last pose kept (before the latest frame's stand-in).
  const PathPose* kept = poses_.empty() ? nullptr : &poses_.back();
  const bool keep = !kept || std::hypot(p.x_m - kept->x_m, p.y_m - kept->y_m, p.z_m - kept->z_m) >= min_step_m_ ||
                    turn_between(p.yaw_rad, kept->yaw_rad) >= min_turn_rad_;
  poses_.push_back(p);
  last_is_kept_ = keep;
  if (keep && poses_.size() >= max_poses_) {
    std::vector<PathPose> thinned;
    thinned.reserve(poses_.size() / 2 + 1);
    for (std::size_t i = 0; i < poses_.size(); i += 2) thinned.push_back(poses_[i]);
    if ((poses_.size() - 1) % 2 != 0) thinned.push_back(poses_.back());  // keep the newest
    poses_ = std::move(thinned);
    min_step_m_ *= 2.0;
    min_turn_rad_ *= 2.0;
  }
}

nlohmann::json PosePath::to_json() const {
  nlohmann::json poses = nlohmann::json::array();
  for (const PathPose& p : poses_) poses.push_back({p.stamp_s, p.x_m, p.y_m, p.z_m, p.yaw_rad});
  return {{"frame", "world"},
          {"fields", {"stamp_s", "x_m", "y_m", "z_m", "yaw_rad"}},
          {"count", poses_.size()},
          {"poses", std::move(poses)}};
}

}  // namespace omni
