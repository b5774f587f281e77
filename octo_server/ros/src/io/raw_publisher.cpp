// The raw radar messages as omniradar/RadarEcho on a topic (C++17: ROS headers).
#include "octo_server/ros/raw_publisher.hpp"

#include <ros/ros.h>

#include <mutex>
#include <stdexcept>

#include "codec.hpp"
#include "node_impl.hpp"

namespace omni::ros_io {

struct RawEchoPublisher::Impl {
  std::unique_ptr<ros::NodeHandle> nh;
  ros::Publisher pub;
  std::mutex mutex;  // publishing (sources may call from more than one thread)
  std::uint32_t seq = 0;
};

RawEchoPublisher::RawEchoPublisher(const std::vector<std::string>& ros_args, const std::string& topic)
    : impl_(std::make_unique<Impl>()) {
  init_ros_once(ros_args);
  impl_->nh = std::make_unique<ros::NodeHandle>();
  // Queued generously: a subscriber that is slow for a moment (rosbag record's disk) loses nothing.
  impl_->pub = impl_->nh->advertise<omniradar::RadarEcho>(topic, 1000);
}

RawEchoPublisher::~RawEchoPublisher() {
  impl_->pub.shutdown();
  impl_->nh.reset();
  ros::shutdown();
}

void RawEchoPublisher::on_echo(const RadarEcho& echo) {
  std::lock_guard lock(impl_->mutex);
  omniradar::RadarEcho msg;
  try {
    msg = rosbag_codec::to_ros(echo, impl_->seq);
  } catch (const std::invalid_argument&) {
    refused_.fetch_add(1);
    return;
  }
  ++impl_->seq;
  impl_->pub.publish(msg);
  published_.fetch_add(1);
}

std::string RawEchoPublisher::describe() const {
  return ros::this_node::getName() + " publishing " + impl_->pub.getTopic() + " (omniradar/RadarEcho)";
}

}  // namespace omni::ros_io
