#include "sim/truth_recorder.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace omni {

TruthRecorder::TruthRecorder(std::vector<TruthObject> objects, double surface_cell_m, double path_step_m,
                             double path_step_deg)
    : path_step_m_(path_step_m), path_step_rad_(path_step_deg * M_PI / 180.0) {
  truth_.objects = std::move(objects);
  truth_.surface_cell_m = surface_cell_m;
}

void TruthRecorder::add_seen_surface(const Vec2& p_world_xy) {
  const auto cell = [&](double v) {
    return static_cast<std::uint32_t>(static_cast<std::int32_t>(std::floor(v / truth_.surface_cell_m)));
  };
  const std::uint64_t key = (static_cast<std::uint64_t>(cell(p_world_xy.x())) << 32) | cell(p_world_xy.y());
  if (cells_.insert(key).second) truth_.seen_surface_xy.push_back(p_world_xy);
}

void TruthRecorder::add_seen_surface(const Vec3& p_world) {
  add_seen_surface(Vec2(p_world.head<2>()));
  // 21 bits per axis (two's complement): +-2^20 cubes, kilometres at centimetre cubes.
  const auto cube = [&](double v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / truth_.surface_cell_m))) & 0x1FFFFFu;
  };
  const std::uint64_t key = (cube(p_world.x()) << 42) | (cube(p_world.y()) << 21) | cube(p_world.z());
  if (cubes_.insert(key).second) truth_.seen_surface_xyz.push_back(p_world);
}

bool TruthRecorder::exceeds_step(const Iso3& from, const Iso3& to) const {
  const double moved_m = (to.translation() - from.translation()).norm();
  const double turned_rad = Eigen::AngleAxisd(from.linear().transpose() * to.linear()).angle();
  return moved_m > path_step_m_ || turned_rad > path_step_rad_;
}

void TruthRecorder::add_radar_pose(int sensor_index, const Iso3& T_world_radar) {
  if (sensor_index < 0) throw std::invalid_argument("TruthRecorder: sensor_index must be >= 0");
  const auto s = static_cast<std::size_t>(sensor_index);
  if (truth_.radar_paths.size() <= s) {
    truth_.radar_paths.resize(s + 1);
    pending_.resize(s + 1);
  }
  const std::vector<Iso3>& path = truth_.radar_paths[s];
  std::optional<Iso3>& pending = pending_[s];
  if (path.empty()) {
    keep(s, T_world_radar);
    return;
  }
  if (pending && exceeds_step(path.back(), T_world_radar)) keep(s, *pending);
  pending = T_world_radar;
}

void TruthRecorder::keep(std::size_t sensor, const Iso3& T_world_radar) {
  truth_.radar_paths[sensor].push_back(T_world_radar);
  if (sensor == 0) truth_.radar_path.push_back(T_world_radar);
}

void TruthRecorder::finish() {
  for (std::size_t s = 0; s < pending_.size(); ++s) {
    if (pending_[s]) keep(s, *pending_[s]);
    pending_[s].reset();
  }
}

}  // namespace omni
