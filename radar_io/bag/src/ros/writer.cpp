#include "radar_io/bag/writer.hpp"

#include <rosbag/bag.h>
#include <rosbag/exceptions.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "codec.hpp"

namespace omni {

namespace {

StampedTransform record_of(double stamp_s, const Iso3& T, const std::string& frame, const std::string& child) {
  StampedTransform r;
  r.stamp_s = stamp_s;
  r.frame_id = frame;
  r.child_frame_id = child;
  r.position = T.translation();
  r.orientation = Eigen::Quaterniond(T.rotation());
  return r;
}

}  // namespace

class BagWriter::Impl {
 public:
  rosbag::Bag bag;
  std::string active_path;
  std::uint32_t echo_seq = 0, odom_seq = 0, map_seq = 0;
  bool open = false;
};

BagWriter::BagWriter(const std::string& path, const BagOptions& options)
    : path_(path), options_(options), impl_(std::make_unique<Impl>()) {
  impl_->active_path = path + ".active";
  try {
    impl_->bag.open(impl_->active_path, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw BagError(impl_->active_path + ": cannot create the bag: " + e.what());
  }
  impl_->open = true;
}

BagWriter::~BagWriter() {
  try {
    close();
  } catch (const std::exception&) {
    // Documented: errors of an implicit close are lost.
  }
}

template <class Write>
static void guarded(const std::string& file, Write&& write) {
  try {
    write();
  } catch (const std::invalid_argument& e) {
    throw BagError(file + ": " + e.what());
  } catch (const rosbag::BagException& e) {
    throw BagError(file + ": cannot write: " + e.what());
  }
}

// ROS 1 bags reject record time 0 (ros::TIME_MIN is 1 ns); header stamps keep their value.
static ros::Time record_time(const ros::Time& stamp) {
  return std::max(stamp, ros::TIME_MIN);
}

void BagWriter::on_echo(const RadarEcho& echo) {
  if (!impl_->open) throw std::logic_error("BagWriter::on_echo after close");
  guarded(impl_->active_path, [&] {
    const omniradar::RadarEcho msg = rosbag_codec::to_ros(echo, impl_->echo_seq++);
    impl_->bag.write(options_.radar_topic, record_time(msg.header.stamp), msg);
  });
  ++messages_;
}

void BagWriter::on_odometry(double stamp_s, const Iso3& T_odom_base) {
  if (!impl_->open) throw std::logic_error("BagWriter::on_odometry after close");
  guarded(impl_->active_path, [&] {
    const nav_msgs::Odometry msg = rosbag_codec::to_ros_odometry(
        record_of(stamp_s, T_odom_base, options_.odom_frame, kBaseFrame), impl_->odom_seq++);
    impl_->bag.write(options_.odom_topic, record_time(msg.header.stamp), msg);
  });
  ++messages_;
}

void BagWriter::on_map_odom(double stamp_s, const Iso3& T_map_odom) {
  if (!impl_->open) throw std::logic_error("BagWriter::on_map_odom after close");
  guarded(impl_->active_path, [&] {
    tf2_msgs::TFMessage msg;
    msg.transforms.push_back(
        rosbag_codec::to_ros_transform(record_of(stamp_s, T_map_odom, options_.map_frame, options_.odom_frame)));
    impl_->bag.write(options_.tf_topic, record_time(msg.transforms[0].header.stamp), msg);
  });
  ++messages_;
}

void BagWriter::on_map(const OccupancyGrid& grid) {
  if (!impl_->open) throw std::logic_error("BagWriter::on_map after close");
  guarded(impl_->active_path, [&] {
    const nav_msgs::OccupancyGrid msg = rosbag_codec::to_ros_grid(grid, impl_->map_seq++);
    impl_->bag.write(options_.map_topic, record_time(msg.header.stamp), msg);
  });
  ++messages_;
}

void BagWriter::close() {
  if (!impl_->open) return;
  impl_->open = false;
  guarded(impl_->active_path, [&] { impl_->bag.close(); });
  if (std::rename(impl_->active_path.c_str(), path_.c_str()) != 0)
    throw BagError(path_ + ": cannot rename " + impl_->active_path + " into place");
}

}  // namespace omni
