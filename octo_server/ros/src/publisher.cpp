#include "octo_server/ros/publisher.hpp"

#include <sstream>
#include <string>

#include "octo_server/map/slice.hpp"

namespace omni {

namespace {

using Clock = std::chrono::steady_clock;

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

OccupancyGrid to_grid(const SliceGrid& slice) {
  OccupancyGrid g;
  g.resolution_m = slice.resolution_m;
  g.width = slice.width;
  g.height = slice.height;
  g.origin_x_m = slice.origin_x_m;
  g.origin_y_m = slice.origin_y_m;
  g.origin_yaw_rad = 0.0;
  g.cells = slice.cells;  // row 0 = lowest y, 0 free, 100 occupied, -1 unknown: nav_msgs' layout
  return g;
}

}  // namespace

ros_io::OctomapBlob octomap_blob(const octomap::OcTree& tree, bool binary) {
  ros_io::OctomapBlob b;
  b.id = tree.getTreeType();
  b.resolution_m = tree.getResolution();
  std::stringstream s;
  if (binary)
    tree.writeBinaryData(s);
  else
    tree.writeData(s);
  b.data = s.str();
  return b;
}

std::vector<ros_io::OccupiedCell> occupied_cells(const RadarMap& map) {
  std::vector<ros_io::OccupiedCell> cells;
  const octomap::OcTree& tree = map.tree();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    cells.push_back({static_cast<float>(it.getX()), static_cast<float>(it.getY()), static_cast<float>(it.getZ()),
                     static_cast<float>(it.getSize()), static_cast<float>(map.intensity_at(it.getKey()))});
  }
  return cells;
}

MapPublisher::MapPublisher(const AppConfig& config, double rate_hz, ros_io::RosNode& node, LiveMap& map,
                           LiveMapper& mapper, RosSource& source)
    : config_(config), rate_hz_(rate_hz), node_(node), map_(map), mapper_(mapper), source_(source), detections_(node) {}

MapPublisher::~MapPublisher() {
  stop();
}

void MapPublisher::start() {
  if (thread_.joinable()) return;
  thread_ = std::thread([this] { loop(); });
}

void MapPublisher::stop() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void MapPublisher::loop() {
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz_));
  auto next_map = Clock::now();
  auto next_status = Clock::now();
  std::unique_lock lock(mutex_);
  while (!stop_) {
    cv_.wait_until(lock, std::min(next_map, next_status), [&] { return stop_; });
    if (stop_) break;
    const auto now = Clock::now();
    lock.unlock();
    if (now >= next_map) {
      // Under the read lock no pipeline step runs: the batch holds whole lines only.
      map_.read([&](const RadarMap&) { detections_.flush(); });
      publish_map();
      next_map = now + period;
    }
    if (now >= next_status) {
      publish_status();
      next_status = now + std::chrono::seconds(1);
    }
    lock.lock();
  }
}

void MapPublisher::publish_map() {
  // A master that came back has the latched topics anew: they need the map again.
  const long registrations = node_.registrations();
  if (map_.version() == published_version_.load() && registrations == published_registrations_) return;
  published_registrations_ = registrations;
  // Frames mapped by now are in the snapshot taken next.
  const double mapped_up_to_s = mapper_.status().last_stamp_s;
  const MapSnapshot snap = map_.shared_snapshot();
  const RadarMap& m = *snap.map;
  ros_io::MapOutputs o;
  o.grid = to_grid(make_slice(m.tree(), config_.map.slice_z_min_m, config_.map.slice_z_max_m));
  o.resolution_m = m.tree().getResolution();
  o.cells = occupied_cells(m);
  o.binary = octomap_blob(m.tree(), true);
  o.full = octomap_blob(m.tree(), false);
  node_.publish(o);
  published_version_.store(snap.version);
  ++publishes_;
  const auto now = Clock::now();
  for (const Clock::time_point arrived : source_.take_arrivals(mapped_up_to_s))
    latency_.add(std::chrono::duration<double>(now - arrived).count());
}

void MapPublisher::publish_status() {
  const MapperStatus s = mapper_.status();
  const LatencySummary p = latency_.summary();
  std::vector<std::pair<std::string, std::string>> v = {
      {"source_state", to_string(s.source_state)},
      {"frames_received", num(static_cast<double>(s.received))},
      {"frames_processed", num(static_cast<double>(s.processed))},
      {"frames_dropped", num(static_cast<double>(s.dropped))},
      {"mapping_errors", num(static_cast<double>(s.mapping_errors))},
      {"queue_depth", num(static_cast<double>(s.queue_depth))},
      {"last_stamp_s", num(s.last_stamp_s)},
      {"map_version", num(static_cast<double>(map_.version()))},
      {"published_version", num(static_cast<double>(published_version_.load()))},
      {"latency_map_ms_p50", num(s.latency.p50_ms)},
      {"latency_map_ms_p99", num(s.latency.p99_ms)},
      {"latency_publish_ms_p50", num(p.p50_ms)},
      {"latency_publish_ms_p99", num(p.p99_ms)},
      {"publishes", num(static_cast<double>(publishes_.load()))},
      {"detections_messages", num(static_cast<double>(detections_.messages()))},
      {"detections_points", num(static_cast<double>(detections_.points()))},
  };
  for (const auto& [name, value] : source_.counters()) v.emplace_back(name, num(value));
  const RosSourceCounts c = source_.counts();
  const bool trouble = c.radar_refused > 0 || c.sweeps_tf_timeout > 0 || c.sweeps_stamp_backwards > 0 || s.dropped > 0;
  std::string message = trouble ? "mapping, with problems (see the counters)" : "mapping";
  if (s.source_state == SourceState::Failed) message = "source failed: " + s.source_error;
  node_.publish_status(s.source_state == SourceState::Failed ? 2 : (trouble ? 1 : 0), message, v);
}

}  // namespace omni
