#include "codec.hpp"

#include <ros/serialization.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace omni {

namespace {

template <class Msg>
RosMessageType type_of() {
  return {ros::message_traits::DataType<Msg>::value(), ros::message_traits::MD5Sum<Msg>::value(),
          ros::message_traits::Definition<Msg>::value()};
}

template <class Msg>
bool deserialize(const std::uint8_t* data, std::uint32_t size, Msg& msg) {
  try {
    // IStream only reads; the const_cast is its API's.
    ros::serialization::IStream stream(const_cast<std::uint8_t*>(data), size);
    ros::serialization::deserialize(stream, msg);
    return true;
  } catch (const ros::serialization::StreamOverrunException&) {
    return false;
  }
}

// Walks the length prefixes of a serialized message without allocating. roscpp's deserializer
// resizes a vector to the length read from the bytes before it checks that the bytes hold that
// many elements, so a corrupt length (up to 2^32 elements) would allocate gigabytes before the
// StreamOverrunException; this check rejects such lengths first. Strings need no check (roscpp
// checks their bytes before copying).
class LengthWalk {
 public:
  LengthWalk(const std::uint8_t* data, std::uint32_t size) : data_(data), left_(size) {}
  bool skip(std::uint64_t n) {
    if (n > left_) return false;
    data_ += n;
    left_ -= n;
    return true;
  }
  bool length(std::uint32_t& n) {
    if (left_ < 4) return false;
    std::memcpy(&n, data_, 4);
    return skip(4);
  }
  bool string() {
    std::uint32_t n = 0;
    return length(n) && skip(n);
  }
  bool header() { return skip(12) && string(); }  // seq, stamp (sec, nsec), frame_id
  // A vector length whose elements (at least element_bytes each when serialized) fit.
  bool vector(std::uint64_t element_bytes) {
    std::uint32_t n = 0;
    return length(n) && n * element_bytes <= left_;
  }

 private:
  const std::uint8_t* data_;
  std::uint64_t left_;
};

// Whether every vector length in a message of `kind` fits in its `size` bytes.
bool vector_lengths_fit(BagTopicKind kind, const std::uint8_t* data, std::uint32_t size) {
  LengthWalk w(data, size);
  switch (kind) {
    case BagTopicKind::Radar:  // header, ric_config, n_sweeps (u8), t_sweep (f64), packed_echo (u32[])
      return w.header() && w.string() && w.skip(1 + 8) && w.vector(4);
    case BagTopicKind::Odometry:  // fixed-size fields and strings only
      return true;
    case BagTopicKind::Tf:  // TransformStamped[]: header (>= 16 bytes), child_frame_id (>= 4), 7 f64
      return w.vector(16 + 4 + 56);
    case BagTopicKind::Map:  // header, info (time 8, f32 4, u32 w, u32 h, pose 56), data (int8[])
      return w.header() && w.skip(8 + 4 + 4 + 4 + 56) && w.vector(1);
  }
  return false;
}

template <class Header>
double seconds(const Header& header) {
  return header.stamp.toSec();
}

template <class RosVector>
Vec3 vec3(const RosVector& v) {
  return {v.x, v.y, v.z};
}

template <class RosQuaternion>
Eigen::Quaterniond quat(const RosQuaternion& q) {
  return {q.w, q.x, q.y, q.z};
}

}  // namespace

const RosMessageType& ros_message_type(BagTopicKind kind) {
  static const RosMessageType radar = type_of<omniradar::RadarEcho>();
  static const RosMessageType odometry = type_of<nav_msgs::Odometry>();
  static const RosMessageType tf = type_of<tf2_msgs::TFMessage>();
  static const RosMessageType map = type_of<nav_msgs::OccupancyGrid>();
  switch (kind) {
    case BagTopicKind::Radar:
      return radar;
    case BagTopicKind::Odometry:
      return odometry;
    case BagTopicKind::Tf:
      return tf;
    case BagTopicKind::Map:
      return map;
  }
  throw std::invalid_argument("ros_message_type: unknown topic kind");
}

namespace rosbag_codec {

std::string strip_slash(const std::string& frame) {
  const auto first = frame.find_first_not_of('/');
  return first == std::string::npos ? std::string() : frame.substr(first);
}

ros::Time to_ros_time(double stamp_s) {
  if (!std::isfinite(stamp_s) || stamp_s < 0.0 || stamp_s >= 4294967296.0)
    throw std::invalid_argument("stamp " + std::to_string(stamp_s) + " s cannot be stored as ROS 1 time (0 .. 2^32 s)");
  const double whole = std::floor(stamp_s);
  auto sec = static_cast<std::uint32_t>(whole);
  auto nsec = static_cast<std::uint32_t>(std::llround((stamp_s - whole) * 1e9));
  if (nsec >= 1000000000u) ++sec, nsec -= 1000000000u;
  return {sec, nsec};
}

bool Decoder::decode(BagTopicKind kind, const std::uint8_t* data, std::uint32_t size, BagMessage& out) {
  out.kind = kind;
  if (!vector_lengths_fit(kind, data, size)) return false;
  switch (kind) {
    case BagTopicKind::Radar: {
      if (!deserialize(data, size, echo_)) return false;
      out.echo.stamp_s = seconds(echo_.header);
      out.echo.ric_config = echo_.ric_config;
      out.echo.n_sweeps = echo_.n_sweeps;
      out.echo.t_sweep_s = echo_.t_sweep;
      out.echo.packed_echo.swap(echo_.packed_echo);  // both keep their capacity
      return true;
    }
    case BagTopicKind::Odometry: {
      if (!deserialize(data, size, odometry_)) return false;
      StampedTransform& o = out.odometry;
      o.stamp_s = seconds(odometry_.header);
      o.frame_id = strip_slash(odometry_.header.frame_id);
      o.child_frame_id = strip_slash(odometry_.child_frame_id);
      o.position = vec3(odometry_.pose.pose.position);
      o.orientation = quat(odometry_.pose.pose.orientation);
      return true;
    }
    case BagTopicKind::Tf: {
      if (!deserialize(data, size, tf_)) return false;
      out.transforms.resize(tf_.transforms.size());
      for (std::size_t i = 0; i < tf_.transforms.size(); ++i) {
        const geometry_msgs::TransformStamped& in = tf_.transforms[i];
        StampedTransform& t = out.transforms[i];
        t.stamp_s = seconds(in.header);
        t.frame_id = strip_slash(in.header.frame_id);
        t.child_frame_id = strip_slash(in.child_frame_id);
        t.position = vec3(in.transform.translation);
        t.orientation = quat(in.transform.rotation);
      }
      return true;
    }
    case BagTopicKind::Map: {
      if (!deserialize(data, size, grid_)) return false;
      const nav_msgs::MapMetaData& info = grid_.info;
      OccupancyGrid& g = out.grid;
      g.stamp_s = seconds(grid_.header);
      g.frame_id = strip_slash(grid_.header.frame_id);
      g.resolution_m = info.resolution;
      g.width = static_cast<int>(info.width);
      g.height = static_cast<int>(info.height);
      g.origin_x_m = info.origin.position.x;
      g.origin_y_m = info.origin.position.y;
      const Eigen::Quaterniond q = quat(info.origin.orientation);
      g.origin_yaw_rad =
          q.coeffs().allFinite() && q.norm() > 0.5
              ? std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()))
              : std::nan("");
      g.cells.swap(grid_.data);
      return true;
    }
  }
  return false;
}

omniradar::RadarEcho to_ros(const RadarEcho& echo, std::uint32_t seq) {
  omniradar::RadarEcho msg;
  msg.header.seq = seq;
  msg.header.stamp = to_ros_time(echo.stamp_s);
  msg.ric_config = echo.ric_config;
  msg.n_sweeps = echo.n_sweeps;
  msg.t_sweep = echo.t_sweep_s;
  msg.packed_echo = echo.packed_echo;
  return msg;
}

nav_msgs::Odometry to_ros_odometry(const StampedTransform& odometry, std::uint32_t seq) {
  nav_msgs::Odometry msg;
  msg.header.seq = seq;
  msg.header.stamp = to_ros_time(odometry.stamp_s);
  msg.header.frame_id = odometry.frame_id;
  msg.child_frame_id = odometry.child_frame_id;
  geometry_msgs::Pose& p = msg.pose.pose;
  p.position.x = odometry.position.x();
  p.position.y = odometry.position.y();
  p.position.z = odometry.position.z();
  p.orientation.x = odometry.orientation.x();
  p.orientation.y = odometry.orientation.y();
  p.orientation.z = odometry.orientation.z();
  p.orientation.w = odometry.orientation.w();
  return msg;
}

nav_msgs::OccupancyGrid to_ros_grid(const OccupancyGrid& grid, std::uint32_t seq) {
  nav_msgs::OccupancyGrid msg;
  msg.header.seq = seq;
  msg.header.stamp = to_ros_time(grid.stamp_s);
  msg.header.frame_id = grid.frame_id;
  msg.info.map_load_time = msg.header.stamp;
  msg.info.resolution = static_cast<float>(grid.resolution_m);
  msg.info.width = static_cast<std::uint32_t>(std::max(0, grid.width));
  msg.info.height = static_cast<std::uint32_t>(std::max(0, grid.height));
  msg.info.origin.position.x = grid.origin_x_m;
  msg.info.origin.position.y = grid.origin_y_m;
  const double yaw = std::isfinite(grid.origin_yaw_rad) ? grid.origin_yaw_rad : 0.0;
  msg.info.origin.orientation.z = std::sin(0.5 * yaw);
  msg.info.origin.orientation.w = std::cos(0.5 * yaw);
  msg.data = grid.cells;
  return msg;
}

geometry_msgs::TransformStamped to_ros_transform(const StampedTransform& transform) {
  geometry_msgs::TransformStamped msg;
  msg.header.stamp = to_ros_time(transform.stamp_s);
  msg.header.frame_id = transform.frame_id;
  msg.child_frame_id = transform.child_frame_id;
  geometry_msgs::Transform& t = msg.transform;
  t.translation.x = transform.position.x();
  t.translation.y = transform.position.y();
  t.translation.z = transform.position.z();
  t.rotation.x = transform.orientation.x();
  t.rotation.y = transform.orientation.y();
  t.rotation.z = transform.orientation.z();
  t.rotation.w = transform.orientation.w();
  return msg;
}

}  // namespace rosbag_codec
}  // namespace omni
