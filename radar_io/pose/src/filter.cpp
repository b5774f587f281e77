#include "radar_io/pose/filter.hpp"

#include <cmath>
#include <stdexcept>

namespace omni {

PoseFilter::PoseFilter(double repeat_window_s) : repeat_window_s_(repeat_window_s) {
  if (!(repeat_window_s >= 0.0)) throw std::invalid_argument("PoseFilter: repeat window must be >= 0");
}

PoseVerdict PoseFilter::check(const StampedTransform& record, Iso3& T_out) {
  if (!std::isfinite(record.stamp_s) || !to_isometry(record, T_out)) {
    ++counts_.invalid;
    return PoseVerdict::Invalid;
  }
  if (has_last_) {
    const bool same_values =
        record.position == last_.position && record.orientation.coeffs() == last_.orientation.coeffs();
    if (same_values && std::abs(record.stamp_s - last_.stamp_s) <= repeat_window_s_) {
      ++counts_.repeats;
      return PoseVerdict::Repeat;
    }
    if (record.stamp_s <= last_.stamp_s) {
      ++counts_.not_increasing;
      return PoseVerdict::NotIncreasing;
    }
  }
  last_ = record;
  has_last_ = true;
  ++counts_.accepted;
  return PoseVerdict::Accepted;
}

}  // namespace omni
