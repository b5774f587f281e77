#pragma once
// Serialized ROS message bytes <-> the plain records of radar_io/bag/records.hpp, through Debian's
// message types (nav_msgs, tf2_msgs) and omniradar::RadarEcho. C++17 (ROS headers).

#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <tf2_msgs/TFMessage.h>

#include <cstdint>
#include <string>

#include "radar_echo_msg.hpp"
#include "radar_io/bag/records.hpp"

namespace omni::rosbag_codec {

// Frame name without leading '/' (tf1-era bags write "/map").
std::string strip_slash(const std::string& frame);

// ros::Time of a stamp in seconds, rounded to the nanosecond. Throws std::invalid_argument for
// a negative or non-finite stamp or one beyond 2^32 s (ROS 1 time cannot hold it).
ros::Time to_ros_time(double stamp_s);

// Holds one scratch message per type so that decoding a stream of messages does not allocate
// (beyond what the records themselves keep growing to).
class Decoder {
 public:
  // Deserializes `size` bytes at `data` as a message of `kind` into the matching member of
  // `out` (and sets out.kind). False when the bytes do not hold a whole message of that type.
  bool decode(BagTopicKind kind, const std::uint8_t* data, std::uint32_t size, BagMessage& out);

 private:
  omniradar::RadarEcho echo_;
  nav_msgs::Odometry odometry_;
  tf2_msgs::TFMessage tf_;
  nav_msgs::OccupancyGrid grid_;
};

// The ROS messages the writer stores; stamps through to_ros_time (so they may throw).
omniradar::RadarEcho to_ros(const RadarEcho& echo, std::uint32_t seq);
nav_msgs::Odometry to_ros_odometry(const StampedTransform& odometry, std::uint32_t seq);
geometry_msgs::TransformStamped to_ros_transform(const StampedTransform& transform);
nav_msgs::OccupancyGrid to_ros_grid(const OccupancyGrid& grid, std::uint32_t seq);

}  // namespace omni::rosbag_codec
