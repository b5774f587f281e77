#include "sim/odometry_drift.hpp"

#include <cmath>

namespace omni {

OdometryDrift::OdometryDrift(std::optional<OdometryNoise> noise, std::uint64_t seed)
    : noise_(noise.value_or(OdometryNoise{})),
      enabled_(noise_.translation_per_m > 0.0 || noise_.yaw_deg_per_m > 0.0),
      rng_(seed) {}

Pose2 OdometryDrift::next(const Pose2& truth) {
  if (!enabled_) return truth;
  if (!last_truth_) {
    last_truth_ = truth;
    odom_ = truth;
    return odom_;
  }
  Pose2 step = between(*last_truth_, truth);
  last_truth_ = truth;
  const double ds_m = std::hypot(step.x_m, step.y_m);
  if (ds_m > 0.0) {
    std::normal_distribution<double> unit(0.0, 1.0);
    const double root = std::sqrt(ds_m);
    const double ex = unit(rng_), ey = unit(rng_), eyaw = unit(rng_);
    step.x_m += noise_.translation_per_m * root * ex;
    step.y_m += noise_.translation_per_m * root * ey;
    step.yaw_rad += noise_.yaw_deg_per_m * (M_PI / 180.0) * root * eyaw;
  }
  odom_ = compose(odom_, step);
  return odom_;
}

}  // namespace omni
