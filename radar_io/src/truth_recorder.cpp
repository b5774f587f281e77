#include "radar_io/truth_recorder.hpp"

#include <cmath>
#include <utility>

namespace omni {

TruthRecorder::TruthRecorder(std::vector<TruthObject> objects, double surface_cell_m,
                             double path_step_m, double path_step_deg)
    : path_step_m_(path_step_m), path_step_rad_(path_step_deg * M_PI / 180.0) {
  truth_.objects = std::move(objects);
  truth_.surface_cell_m = surface_cell_m;
}

void TruthRecorder::add_seen_surface(const Vec2& p_world_xy) {
  const auto cell = [&](double v) {
    return static_cast<std::uint32_t>(static_cast<std::int32_t>(
        std::floor(v / truth_.surface_cell_m)));
  };
  const std::uint64_t key = (static_cast<std::uint64_t>(cell(p_world_xy.x())) << 32) |
                            cell(p_world_xy.y());
  if (cells_.insert(key).second) truth_.seen_surface_xy.push_back(p_world_xy);
}

bool TruthRecorder::exceeds_step(const Iso3& from, const Iso3& to) const {
  const double moved_m = (to.translation() - from.translation()).norm();
  const double turned_rad = Eigen::AngleAxisd(from.linear().transpose() * to.linear()).angle();
  return moved_m > path_step_m_ || turned_rad > path_step_rad_;
}

void TruthRecorder::add_radar_pose(const Iso3& T_world_radar) {
  std::vector<Iso3>& path = truth_.radar_path;
  if (path.empty()) {
    path.push_back(T_world_radar);
    return;
  }
  if (pending_ && exceeds_step(path.back(), T_world_radar)) path.push_back(*pending_);
  pending_ = T_world_radar;
}

void TruthRecorder::finish() {
  if (pending_) truth_.radar_path.push_back(*pending_);
  pending_.reset();
}

}  // namespace omni
