#include "radar_io/pose/track.hpp"

#include <algorithm>
#include <cmath>

namespace omni {

Iso3 interpolate_pose(const Iso3& a, const Iso3& b, double u) {
  if (u <= 0.0) return a;
  if (u >= 1.0) return b;
  const Eigen::Quaterniond qa(a.rotation()), qb(b.rotation());
  Iso3 T = Iso3::Identity();
  T.linear() = qa.slerp(u, qb).toRotationMatrix();  // Eigen's slerp takes the shorter arc
  T.translation() = (1.0 - u) * a.translation() + u * b.translation();
  return T;
}

bool PoseTrack::push(double stamp_s, const Iso3& T) {
  if (!std::isfinite(stamp_s) || (!poses_.empty() && stamp_s <= poses_.back().stamp_s)) return false;
  poses_.push_back({stamp_s, T});
  return true;
}

std::optional<Iso3> PoseTrack::at(double t_s) const {
  if (poses_.empty() || !(t_s >= poses_.front().stamp_s) || !(t_s <= poses_.back().stamp_s)) return std::nullopt;
  // First sample stamped after t_s; the one before it is at or before t_s.
  const auto next =
      std::upper_bound(poses_.begin(), poses_.end(), t_s, [](double t, const StampedPose& p) { return t < p.stamp_s; });
  const StampedPose& before = *std::prev(next);
  if (next == poses_.end() || before.stamp_s == t_s) return before.T;
  const double u = (t_s - before.stamp_s) / (next->stamp_s - before.stamp_s);
  return interpolate_pose(before.T, next->T, u);
}

Iso3 PoseTrack::at_or_hold(double t_s) const {
  if (poses_.empty()) return Iso3::Identity();
  if (t_s <= poses_.front().stamp_s) return poses_.front().T;
  if (t_s >= poses_.back().stamp_s) return poses_.back().T;
  return *at(t_s);
}

void PoseTrack::forget_before(double t_s) {
  while (poses_.size() >= 2 && poses_[1].stamp_s <= t_s) poses_.pop_front();
}

}  // namespace omni
