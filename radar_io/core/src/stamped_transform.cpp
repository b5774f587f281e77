#include "radar_io/core/stamped_transform.hpp"

#include <cmath>

namespace omni {

bool to_isometry(const StampedTransform& record, Iso3& T_frame_child) {
  const Eigen::Quaterniond& q = record.orientation;
  if (!record.position.allFinite() || !q.coeffs().allFinite()) return false;
  if (std::abs(q.squaredNorm() - 1.0) > 0.01) return false;
  T_frame_child = Iso3::Identity();
  T_frame_child.translation() = record.position;
  T_frame_child.linear() = q.normalized().toRotationMatrix();
  return true;
}

}  // namespace omni
