#pragma once
// The messages of a thesis recording (docs/data-formats.md#bag-layout) as plain values, the way the
// bag adapter (radar_io/bag/reader.hpp, radar_io/bag/writer.hpp) reads and writes them. No ROS types in here.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "radar_io/core/occupancy_grid.hpp"
#include "radar_io/core/radar_echo.hpp"
#include "radar_io/core/stamped_transform.hpp"
#include "radar_io/core/types.hpp"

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
