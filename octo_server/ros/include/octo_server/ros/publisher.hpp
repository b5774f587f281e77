#pragma once
// Publishes the live map on octomap_server's topics (octo_server/ros/node.hpp) at ros.publish_rate_hz,
// only when the map's version changed, from the map's shared snapshot (octo_server/live/map.hpp), and
// ~status once a second; flushes ~detections at the same rate. Measures the latency from a radar message's arrival to
// the first publish of a map that includes it.

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "octo_server/config/app_config.hpp"
#include "octo_server/live/map.hpp"
#include "octo_server/live/mapper.hpp"
#include "octo_server/live/meters.hpp"
#include "octo_server/ros/detections.hpp"
#include "octo_server/ros/node.hpp"
#include "octo_server/ros/source.hpp"

namespace omni {

// The octomap_msgs data of a tree: OcTree::writeBinaryData (binary) or writeData (full), as
// octomap_msgs' binaryMapToMsg / fullMapToMsg fill it.
ros_io::OctomapBlob octomap_blob(const octomap::OcTree& tree, bool binary);
// Every occupied leaf (centre, edge, mean intensity).
std::vector<ros_io::OccupiedCell> occupied_cells(const RadarMap& map);

class MapPublisher {
 public:
  // Not owned; all must outlive the publisher.
  MapPublisher(const AppConfig& config, double rate_hz, ros_io::RosNode& node, LiveMap& map, LiveMapper& mapper,
               RosSource& source);
  ~MapPublisher();
  MapPublisher(const MapPublisher&) = delete;
  MapPublisher& operator=(const MapPublisher&) = delete;

  void start();
  void stop();  // idempotent
  // Radar message arrival -> first publish of a map holding its sweep.
  LatencySummary publish_latency() const { return latency_.summary(); }
  long publishes() const { return publishes_.load(); }
  // ~detections: register it as the mapper's pipeline observer before the mapper starts.
  DetectionTap& detections() { return detections_; }

 private:
  void loop();
  void publish_map();
  void publish_status();

  const AppConfig& config_;
  const double rate_hz_;
  ros_io::RosNode& node_;
  LiveMap& map_;
  LiveMapper& mapper_;
  RosSource& source_;
  LatencyWindow latency_;
  DetectionTap detections_;
  std::atomic<long> publishes_{0};
  std::atomic<unsigned long> published_version_{~0ul};
  long published_registrations_ = 0;  // the loop's thread only
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace omni
