#include "doppler/travel_direction.hpp"

#include <algorithm>
#include <stdexcept>

namespace omni {

TravelDirection::TravelDirection(double span_m) : span_m_(span_m) {
  if (!(span_m > 0.0)) throw std::invalid_argument("TravelDirection: span_m must be > 0");
}

void TravelDirection::push(double mileage_m, const Vec3& p_world_radar, const Eigen::Quaterniond& q_world_radar) {
  poses_.push_back({mileage_m, p_world_radar, q_world_radar});
  // Keep one pose at or before newest - span, and nothing older (callers ask for at most a window
  // back, which a span at least the window long covers).
  while (poses_.size() > 2 && poses_[1].mileage_m <= mileage_m - span_m_) poses_.pop_front();
}

std::optional<Vec3> TravelDirection::direction(double from_mileage_m, const Eigen::Quaterniond& q_world_radar) const {
  if (poses_.size() < 2) return std::nullopt;
  const double start_m = std::min(from_mileage_m, poses_.back().mileage_m - span_m_);
  Vec3 sum_radar = Vec3::Zero();
  for (std::size_t i = 1; i < poses_.size(); ++i) {
    if (poses_[i].mileage_m <= start_m) continue;
    const Eigen::Quaterniond q_mid = poses_[i - 1].q_world_radar.slerp(0.5, poses_[i].q_world_radar);
    sum_radar += q_mid.conjugate() * (poses_[i].p_world_radar - poses_[i - 1].p_world_radar);
  }
  const double n = sum_radar.norm();
  if (!(n > 0.0)) return std::nullopt;
  return Vec3(q_world_radar * (sum_radar / n));
}

}  // namespace omni
