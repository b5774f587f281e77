#include "octo_server/ros/detections.hpp"

#include <algorithm>

namespace omni {

void DetectionTap::on_line(const RangeLine& line) {
  std::lock_guard lock(mutex_);
  publish_locked();
  line_stamp_s_ = std::max(line_stamp_s_, line.stamp_s);
}

void DetectionTap::on_detection(const Detection& detection, const std::optional<Vec3>& p_world) {
  if (!p_world) return;
  std::lock_guard lock(mutex_);
  if (batch_.empty()) stamp_s_ = std::max(line_stamp_s_, published_s_);
  stamp_s_ = std::max(stamp_s_, detection.stamp_s);
  batch_.push_back({static_cast<float>(p_world->x()), static_cast<float>(p_world->y()),
                    static_cast<float>(p_world->z()), static_cast<float>(detection.height)});
}

void DetectionTap::flush() {
  std::lock_guard lock(mutex_);
  publish_locked();
}

void DetectionTap::publish_locked() {
  if (batch_.empty()) return;
  node_.publish_detections(batch_, stamp_s_);
  published_s_ = stamp_s_;
  points_.fetch_add(static_cast<long>(batch_.size()));
  messages_.fetch_add(1);
  batch_.clear();
}

}  // namespace omni
