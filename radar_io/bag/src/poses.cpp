#include "radar_io/bag/poses.hpp"

namespace omni {

std::optional<Iso3> BagPoses::T_map_base(double t_s) const {
  const std::optional<Iso3> T_odom_base = odom_base_.at(t_s);
  if (!T_odom_base) return std::nullopt;
  return map_odom_.at_or_hold(t_s) * *T_odom_base;
}

std::optional<Iso3> BagPoses::T_map_radar(double t_s) const {
  const std::optional<Iso3> T = T_map_base(t_s);
  if (!T) return std::nullopt;
  return *T * T_base_radar_;
}

void BagPoses::forget_before(double t_s) {
  odom_base_.forget_before(t_s);
  map_odom_.forget_before(t_s);
}

}  // namespace omni
