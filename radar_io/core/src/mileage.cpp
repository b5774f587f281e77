#include "radar_io/core/mileage.hpp"

#include <algorithm>

namespace omni {

void RadarMileage::add(const Iso3& T_map_radar) {
  const Vec3 p = T_map_radar.translation();
  if (!anchor_p_) {
    anchor_p_ = p;
    return;
  }
  const double from_anchor_m = (p - *anchor_p_).norm();
  if (from_anchor_m >= chord_m_) {
    anchor_mileage_m_ += from_anchor_m;
    anchor_p_ = p;
    mileage_m_ = std::max(mileage_m_, anchor_mileage_m_);
  } else {
    mileage_m_ = std::max(mileage_m_, anchor_mileage_m_ + from_anchor_m);
  }
}

}  // namespace omni
