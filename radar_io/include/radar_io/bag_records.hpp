#pragma once
// The messages of a thesis recording (radar-contract.md section 2) as plain values, the way the
// bag adapter (bag_reader.hpp, bag_writer.hpp) reads and writes them. No ROS types in here.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "radar_io/occupancy_grid.hpp"
#include "radar_io/radar_echo.hpp"
#include "radar_io/types.hpp"

namespace omni {

// A bag file that cannot be read or written at all (missing, not a ROS bag v2.0, unreadable
// header, not creatable). what() names the file.
class BagError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The four message types of a thesis bag.
enum class BagTopicKind { Radar, Odometry, Tf, Map };

// ROS type name, MD5 and full definition text (as stored in a bag's connection header).
struct RosMessageType {
  std::string datatype;
  std::string md5sum;
  std::string definition;
};

// omniradar/RadarEcho, nav_msgs/Odometry, tf2_msgs/TFMessage or nav_msgs/OccupancyGrid; the
// last three straight from Debian's message headers.
const RosMessageType& ros_message_type(BagTopicKind kind);

// A stamped transform as a ROS message carries it: the pose of child_frame_id in frame_id
// (position, then orientation as a quaternion), values exactly as stored, unchecked.
struct StampedTransform {
  double stamp_s = 0.0;
  std::string frame_id;        // no leading '/'
  std::string child_frame_id;  // no leading '/'
  Vec3 position = Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

// One nav_msgs/Odometry (its pose; frame_id = odom, child = base_footprint) or one transform of a
// tf2_msgs/TFMessage.
using OdometryRecord = StampedTransform;
using TransformRecord = StampedTransform;

// T_frame_child of a record whose values are finite and whose quaternion's squared norm lies
// within 0.01 of 1 (tf2's tolerance; it is normalised); false otherwise.
bool to_isometry(const StampedTransform& record, Iso3& T_frame_child);

// One message read from a bag: `kind` says which member holds it. The members keep their
// capacity when the same BagMessage is reused for the next message.
struct BagMessage {
  BagTopicKind kind = BagTopicKind::Radar;
  double record_time_s = 0.0;  // when the recorder received it (the bag's time, not the header's)
  RadarEcho echo;
  OdometryRecord odometry;
  std::vector<TransformRecord> transforms;
  OccupancyGrid grid;
};

// One topic of a bag, as its connection records describe it.
struct BagTopicInfo {
  std::string topic;
  std::string datatype;
  std::string md5sum;
  long messages = 0;  // from the index; -1 when the bag had to be scanned without one
};

}  // namespace omni
