#pragma once
// RosNode's state (C++17: ROS headers), shared by node.cpp (input, tf) and publish.cpp (topics,
// services).

#include <ros/ros.h>
#include <tf2/buffer_core.h>
#include <topic_tools/shape_shifter.h>

#include <atomic>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "octo_server/ros/node.hpp"
#include "radar_io/bag/records.hpp"

namespace omni::ros_io {

// ros::init once per process (node octo_server, no SIGINT handler), with the command line's
// name:=value remappings.
void init_ros_once(const std::vector<std::string>& ros_args);

class RosNode::Impl {
 public:
  struct RawTopic;

  Impl(const NodeOptions& options, NodeHandlers handlers);

  void subscribe(BagTopicKind kind, const std::string& topic);
  ros::Subscriber subscriber_for(RawTopic& r);
  // A fresh subscription of r's topic a second from now (see node.cpp).
  void resubscribe_later(RawTopic& r);
  void on_raw(RawTopic& r, const ros::MessageEvent<topic_tools::ShapeShifter const>& event);
  void add_transforms(const std::vector<TransformRecord>& transforms, bool is_static, const std::string& authority);
  // Into the tf2 buffer; false (counted) when tf2 refuses it.
  bool insert(const TransformRecord& t, bool is_static, const std::string& authority);
  // A transform was added: wakes wait_tf().
  void bump();
  void warn_once(const std::string& key, const std::string& line);
  void warn_once_locked(const std::string& key, const std::string& line);
  // The publishers and services (publish.cpp); again (shut down first) with `again`.
  void advertise(bool again = false);
  // The master's pid, or nullopt when it does not answer.
  std::optional<int> master_pid() const;
  // The master poll (a wall timer, once a second): logs a lost master once, registers everything
  // again with one that is back.
  void poll_master();
  void register_again();

  NodeOptions options;
  NodeHandlers handlers;
  tf2::BufferCore buffer;  // thread-safe
  std::unique_ptr<ros::NodeHandle> nh, pnh;
  std::vector<std::unique_ptr<RawTopic>> topics;
  std::vector<ros::ServiceServer> services;
  ros::Publisher grid_pub, cloud_pub, markers_pub, binary_pub, full_pub, status_pub, detections_pub;
  std::unique_ptr<ros::AsyncSpinner> spinner;
  ros::WallTimer master_timer;
  std::optional<int> master_pid_seen;  // the poll's thread only
  bool master_up = true;               // ... likewise
  std::atomic<long> registrations{0};
  std::mutex registration_mutex;  // subscriptions replaced (resubscribe_later, register_again)
  std::mutex publish_mutex;       // the publishers: publishing vs advertising again
  std::atomic<bool> odom_from_tf{false};
  std::uint32_t seq = 0;

  mutable std::mutex mutex;  // guards the fields below
  TfCounters counters;
  std::map<std::string, double> newest_stamp;  // per edge "parent -> child"
  std::set<std::string> known_frames;
  std::optional<Iso3> first_map_odom;
  std::vector<std::pair<TransformRecord, std::string>> statics;  // /tf_static's, kept across clears
  std::set<std::string> warned;

  mutable std::mutex wait_mutex;  // guards generation and interrupted
  mutable std::condition_variable tf_added;
  std::uint64_t generation = 0;
  bool interrupted = false;
};

}  // namespace omni::ros_io
