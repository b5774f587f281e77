#pragma once
// The ROS 1 side of `octo_server --source ros` (README "ROS node"): roscpp, tf2 and topic_tools
// behind plain C++ types, so that only octo_ros_io (C++17) sees ROS headers. The node `octo_server`
// subscribes the radar topic (any type, checked against omniradar/RadarEcho's name and MD5 per
// message), the odometry, /tf and /tf_static (into one tf2 buffer), advertises octomap_server's
// topics and services and hands what arrives to the handlers below, on roscpp's spinner threads.
// It polls the master once a second: when it went away and is back (or another one answers on its
// URI), every subscription, topic and service is registered again.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "radar_io/core/occupancy_grid.hpp"
#include "radar_io/core/radar_echo.hpp"
#include "radar_io/core/stamped_transform.hpp"
#include "radar_io/core/types.hpp"

namespace omni::ros_io {

struct NodeOptions {
  std::vector<std::string> ros_args;  // name:=value remappings from the command line (roslaunch's)
  std::string radar_topic = "/omniradar_node/radar_raw";
  std::string odom_topic = "/odom";
  std::string map_frame = "map";
  std::string odom_frame = "odom";
  std::string base_frame = "base_footprint";
  int queue_messages = 1000;  // per subscription
  // false (`--poses ros`): odometry and tf only, no radar topic, no map topics or services.
  bool radar_and_map = true;
};

// One octree as octomap_msgs/Octomap carries it.
struct OctomapBlob {
  std::string id = "OcTree";
  double resolution_m = 0.0;
  std::string data;  // OcTree::writeBinaryData (binary) or OcTree::writeData (full)
};

// An occupied leaf: its centre in the map frame, edge length, occupancy and mean echo intensity.
struct OccupiedCell {
  float x = 0, y = 0, z = 0;
  float size_m = 0;
  float intensity = 0;
};

// A point of ~detections: a mapped detection in the map frame and its peak height.
struct CloudPoint {
  float x = 0, y = 0, z = 0;
  float intensity = 0;
};

// One map version, as published (every topic latched, as octomap_server's).
struct MapOutputs {
  OccupancyGrid grid;               // projected_map
  std::vector<OccupiedCell> cells;  // octomap_point_cloud_centers, occupied_cells_vis_array
  double resolution_m = 0.0;
  OctomapBlob binary, full;  // octomap_binary, octomap_full
};

// What arrives from ROS. Called on roscpp's threads; must not throw (except where noted).
struct NodeHandlers {
  // A radar message of the right type and MD5, decoded, with the time it arrived.
  std::function<void(RadarEcho&&, std::chrono::steady_clock::time_point)> on_echo;
  // A radar message refused: `reason` names the topic, the publisher, its type and MD5 and the
  // expected ones. Called for every refused message (the receiver logs once and counts).
  std::function<void(const std::string& reason)> on_refused;
  // An odometry message (frames without leading '/'). The receiver screens it and calls
  // RosNode::add_odometry for the poses it accepts.
  std::function<void(const OdometryRecord&)> on_odometry;
  // ~reset (std_srvs/Empty).
  std::function<void()> on_reset;
  // ~clear_bbx (octomap_msgs/BoundingBoxQuery): known voxels in [min, max] become free; returns the
  // number cleared. May throw std::invalid_argument (the service then fails).
  std::function<std::size_t(const Vec3& min, const Vec3& max)> on_clear_bbx;
  // octomap_binary / octomap_full (octomap_msgs/GetOctomap): the current map.
  std::function<OctomapBlob(bool binary)> get_octomap;
  // Lines for the log (the node's own messages: refused connections, tf problems, the master).
  std::function<void(const std::string&)> info, warn;
};

// The answer of a transform lookup at a stamp.
enum class TfStatus {
  Ok,       // T holds the transform
  Future,   // the stamp lies after the newest data (wait for more)
  Past,     // the stamp lies before the oldest data kept (it will never come)
  Unknown,  // no chain between the frames (yet)
};

struct TfLookup {
  TfStatus status = TfStatus::Unknown;
  Iso3 T = Iso3::Identity();
};

// Counts of the transform input.
struct TfCounters {
  long tf_messages = 0;          // /tf and /tf_static messages
  long tf_rejected = 0;          // transforms tf2 refused (NaN, bad quaternion, empty frame names)
  long tf_stamps_backwards = 0;  // transforms older than the newest of their edge by more than 1 s
  long tf_buffer_clears = 0;     // ... each of which cleared the tf buffer (static transforms kept)
  long odometry_messages = 0;
  long odometry_from_tf = 0;      // odometry not added because /tf carries odom -> base itself
  long master_lost = 0;           // the master stopped answering
  long master_registrations = 0;  // ... came back (or was replaced): everything registered again
};

class RosNode {
 public:
  // ros::init (node name octo_server, no SIGINT handler: the program's own saves the map), a node
  // handle (waits for the master of ROS_MASTER_URI), the subscriptions and advertisements. Nothing
  // is delivered before start().
  RosNode(const NodeOptions& options, NodeHandlers handlers);
  // Stops the spinner and shuts the node down.
  ~RosNode();
  RosNode(const RosNode&) = delete;
  RosNode& operator=(const RosNode&) = delete;

  // Sets the handlers of the services and the map (before start()).
  void set_map_handlers(std::function<void()> on_reset,
                        std::function<std::size_t(const Vec3&, const Vec3&)> on_clear_bbx,
                        std::function<OctomapBlob(bool)> get_octomap);
  // Starts roscpp's spinner threads.
  void start();
  // Stops them (waiting for running callbacks): no handler is called afterwards. Idempotent.
  void stop_spinning();
  // False once ROS asked the node to shut down (`rosnode kill`, a node of the same name).
  bool ok() const;

  // Adds odometry (odom_frame -> base_frame) to the tf buffer, unless /tf carries that edge
  // itself. Thread-safe.
  void add_odometry(const OdometryRecord& odometry);
  // T_parent_child at stamp t_s (interpolated by tf2). Never blocks.
  TfLookup lookup(const std::string& parent, const std::string& child, double t_s) const;
  // The newest T_parent_child, and the oldest one seen since the start (held before the first).
  TfLookup lookup_latest(const std::string& parent, const std::string& child) const;
  std::optional<Iso3> first_map_odom() const;
  // The newest stamp added for the edge parent -> child (odometry included).
  std::optional<double> newest_stamp(const std::string& parent, const std::string& child) const;
  // Whether `frame` was ever named by a transform.
  bool frame_known(const std::string& frame) const;
  // Counts transforms added (any edge); wait_tf() waits for it to pass `seen`.
  std::uint64_t tf_generation() const;
  // Waits until tf_generation() != seen, `until`, or interrupt(); returns tf_generation().
  std::uint64_t wait_tf(std::uint64_t seen, std::chrono::steady_clock::time_point until) const;
  // Wakes every wait_tf() for good.
  void interrupt();

  // Publishes one map version in the map frame, stamped now.
  void publish(const MapOutputs& outputs);
  // Publishes ~detections (sensor_msgs/PointCloud2, x y z intensity) in the map frame, stamped stamp_s.
  void publish_detections(const std::vector<CloudPoint>& points, double stamp_s);
  // Publishes ~status (diagnostic_msgs/DiagnosticArray, one status "octo_server" with these values;
  // level 0 OK, 1 WARN, 2 ERROR).
  void publish_status(int level, const std::string& message,
                      const std::vector<std::pair<std::string, std::string>>& values);

  TfCounters tf_counters() const;
  // How often the node registered its topics and services again with a master that came back
  // (roscpp does not by itself): a latched map must then be published again.
  long registrations() const;
  // The node's fully qualified name (e.g. /octo_server).
  std::string name() const;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// md5sum and datatype of the messages the node speaks, as its generated headers declare them (the
// tests compare them with what genmsg computes from the shipped definitions).
std::vector<std::pair<std::string, std::string>> message_md5s();

}  // namespace omni::ros_io
