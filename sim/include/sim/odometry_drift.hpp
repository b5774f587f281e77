#pragma once
// Simulated wheel odometry: the true base poses plus a random walk that grows with distance.

#include <cstdint>
#include <optional>
#include <random>

#include "radar_io/core/pose2.hpp"
#include "sim/scene.hpp"

namespace omni {

class OdometryDrift {
 public:
  // No noise (std::nullopt or zero std-devs): the odometry reports the truth exactly.
  OdometryDrift(std::optional<OdometryNoise> noise, std::uint64_t seed);

  // Feeds the next true pose in time order and returns the odometry pose for it. The first
  // pose is reported exactly; every later increment of base travel ds (metres, in the previous
  // pose's frame) gets independent errors of std translation_per_m * sqrt(ds) on x and y and
  // yaw_deg_per_m * sqrt(ds) on yaw, composed onto the previous odometry pose.
  Pose2 next(const Pose2& truth);

 private:
  OdometryNoise noise_;
  bool enabled_ = false;
  std::mt19937_64 rng_;
  std::optional<Pose2> last_truth_;
  Pose2 odom_;
};

}  // namespace omni
