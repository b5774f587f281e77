// octomap_server's topics and services, filled from the plain map outputs (C++17: ROS headers).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <nav_msgs/OccupancyGrid.h>
#include <octomap_msgs/BoundingBoxQuery.h>
#include <octomap_msgs/GetOctomap.h>
#include <octomap_msgs/Octomap.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Empty.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>

#include "codec.hpp"
#include "node_impl.hpp"

namespace omni::ros_io {

namespace {

constexpr int kTreeDepth = 16;  // OcTree's

// octomap_server's heightMapColor: hue from the height h in [0, 1], full saturation and value.
std_msgs::ColorRGBA height_color(double h) {
  std_msgs::ColorRGBA c;
  c.a = 1.0f;
  h -= std::floor(h);
  h *= 6.0;
  const int i = static_cast<int>(std::floor(h));
  double f = h - i;
  if (!(i & 1)) f = 1 - f;  // if i is even
  const double s = 1.0, v = 1.0, m = v * (1 - s), n = v * (1 - s * f);
  double r = 0, g = 0, b = 0;
  switch (i) {
    case 6:
    case 0:
      r = v, g = n, b = m;
      break;
    case 1:
      r = n, g = v, b = m;
      break;
    case 2:
      r = m, g = v, b = n;
      break;
    case 3:
      r = m, g = n, b = v;
      break;
    case 4:
      r = n, g = m, b = v;
      break;
    case 5:
      r = v, g = m, b = n;
      break;
    default:
      r = 1, g = 0.5, b = 0.5;
      break;
  }
  c.r = static_cast<float>(r), c.g = static_cast<float>(g), c.b = static_cast<float>(b);
  return c;
}

octomap_msgs::Octomap octomap_msg(const OctomapBlob& blob, bool binary, const std::string& frame, ros::Time stamp) {
  octomap_msgs::Octomap m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.binary = binary;
  m.id = blob.id;
  m.resolution = blob.resolution_m;
  m.data.resize(blob.data.size());
  std::memcpy(m.data.data(), blob.data.data(), blob.data.size());
  return m;
}

// x y z intensity, FLOAT32 each, of cells or points.
template <class Point>
sensor_msgs::PointCloud2 cloud_msg(const std::vector<Point>& cells, const std::string& frame, ros::Time stamp) {
  sensor_msgs::PointCloud2 c;
  c.header.frame_id = frame;
  c.header.stamp = stamp;
  c.height = 1;
  c.width = static_cast<std::uint32_t>(cells.size());
  const char* names[] = {"x", "y", "z", "intensity"};
  for (std::uint32_t i = 0; i < 4; ++i) {
    sensor_msgs::PointField f;
    f.name = names[i];
    f.offset = 4 * i;
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    c.fields.push_back(f);
  }
  c.is_bigendian = false;
  c.point_step = 16;
  c.row_step = c.point_step * c.width;
  c.is_dense = true;
  c.data.resize(static_cast<std::size_t>(c.row_step));
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const float v[4] = {cells[i].x, cells[i].y, cells[i].z, cells[i].intensity};
    std::memcpy(c.data.data() + 16 * i, v, sizeof v);
  }
  return c;
}

// One CUBE_LIST per tree depth, as octomap_server: markers of depths without cells are deleted.
visualization_msgs::MarkerArray markers_msg(const std::vector<OccupiedCell>& cells, double resolution_m,
                                            const std::string& frame, ros::Time stamp) {
  visualization_msgs::MarkerArray a;
  a.markers.resize(kTreeDepth + 1);
  double z_min = 0, z_max = 0;
  if (!cells.empty()) {
    const auto [lo, hi] = std::minmax_element(cells.begin(), cells.end(),
                                              [](const OccupiedCell& p, const OccupiedCell& q) { return p.z < q.z; });
    z_min = lo->z, z_max = hi->z;
  }
  for (const OccupiedCell& cell : cells) {
    const double levels = resolution_m > 0 ? std::log2(cell.size_m / resolution_m) : 0.0;
    const int depth = std::clamp(kTreeDepth - static_cast<int>(std::lround(levels)), 0, kTreeDepth);
    visualization_msgs::Marker& m = a.markers[static_cast<std::size_t>(depth)];
    geometry_msgs::Point p;
    p.x = cell.x, p.y = cell.y, p.z = cell.z;
    m.points.push_back(p);
    const double h = z_max > z_min ? (1.0 - std::clamp((cell.z - z_min) / (z_max - z_min), 0.0, 1.0)) * 0.8 : 0.0;
    m.colors.push_back(height_color(h));
  }
  for (int d = 0; d <= kTreeDepth; ++d) {
    visualization_msgs::Marker& m = a.markers[static_cast<std::size_t>(d)];
    m.header.frame_id = frame;
    m.header.stamp = stamp;
    m.ns = frame;
    m.id = d;
    m.type = visualization_msgs::Marker::CUBE_LIST;
    const double size = resolution_m * std::pow(2.0, kTreeDepth - d);
    m.scale.x = m.scale.y = m.scale.z = size;
    m.pose.orientation.w = 1.0;
    m.color.r = 0.0f, m.color.g = 0.0f, m.color.b = 1.0f, m.color.a = 1.0f;
    m.action = m.points.empty() ? visualization_msgs::Marker::DELETE : visualization_msgs::Marker::ADD;
  }
  return a;
}

}  // namespace

void RosNode::Impl::advertise(bool again) {
  std::lock_guard lock(publish_mutex);
  if (again) {
    // A name still advertised would not be registered with the new master: everything goes first.
    for (ros::Publisher* p :
         {&grid_pub, &cloud_pub, &markers_pub, &binary_pub, &full_pub, &status_pub, &detections_pub})
      p->shutdown();
    for (ros::ServiceServer& s : services) s.shutdown();
    services.clear();
  }
  // Names as octomap_server's: topics in the node's namespace, reset and clear_bbx private; latched,
  // as octomap_server's by default, so a late subscriber (RViz started later) gets the map.
  grid_pub = nh->advertise<nav_msgs::OccupancyGrid>("projected_map", 1, true);
  cloud_pub = nh->advertise<sensor_msgs::PointCloud2>("octomap_point_cloud_centers", 1, true);
  markers_pub = nh->advertise<visualization_msgs::MarkerArray>("occupied_cells_vis_array", 1, true);
  binary_pub = nh->advertise<octomap_msgs::Octomap>("octomap_binary", 1, true);
  full_pub = nh->advertise<octomap_msgs::Octomap>("octomap_full", 1, true);
  status_pub = pnh->advertise<diagnostic_msgs::DiagnosticArray>("status", 1, true);
  // One message per range line (not latched: a stream for tuning, queued so none is lost to a burst).
  detections_pub = pnh->advertise<sensor_msgs::PointCloud2>("detections", 100, false);

  boost::function<bool(std_srvs::Empty::Request&, std_srvs::Empty::Response&)> reset =
      [this](std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
        if (!handlers.on_reset) return false;
        handlers.on_reset();
        return true;
      };
  services.push_back(pnh->advertiseService("reset", reset));
  boost::function<bool(octomap_msgs::BoundingBoxQuery::Request&, octomap_msgs::BoundingBoxQuery::Response&)> clear =
      [this](octomap_msgs::BoundingBoxQuery::Request& req, octomap_msgs::BoundingBoxQuery::Response&) {
        if (!handlers.on_clear_bbx) return false;
        try {
          handlers.on_clear_bbx(Vec3(req.min.x, req.min.y, req.min.z), Vec3(req.max.x, req.max.y, req.max.z));
          return true;
        } catch (const std::exception& e) {
          if (handlers.warn) handlers.warn(std::string("clear_bbx refused: ") + e.what());
          return false;
        }
      };
  services.push_back(pnh->advertiseService("clear_bbx", clear));
  for (const bool binary : {true, false}) {
    boost::function<bool(octomap_msgs::GetOctomap::Request&, octomap_msgs::GetOctomap::Response&)> get =
        [this, binary](octomap_msgs::GetOctomap::Request&, octomap_msgs::GetOctomap::Response& res) {
          if (!handlers.get_octomap) return false;
          res.map = octomap_msg(handlers.get_octomap(binary), binary, options.map_frame, ros::Time::now());
          return true;
        };
    services.push_back(nh->advertiseService(binary ? "octomap_binary" : "octomap_full", get));
  }
}

void RosNode::publish(const MapOutputs& o) {
  std::lock_guard lock(impl_->publish_mutex);
  const ros::Time now = ros::Time::now();
  const std::string& frame = impl_->options.map_frame;
  nav_msgs::OccupancyGrid grid = rosbag_codec::to_ros_grid(o.grid, ++impl_->seq);
  grid.header.frame_id = frame;
  grid.header.stamp = now;
  grid.info.map_load_time = now;
  impl_->grid_pub.publish(grid);
  impl_->cloud_pub.publish(cloud_msg(o.cells, frame, now));
  impl_->markers_pub.publish(markers_msg(o.cells, o.resolution_m, frame, now));
  impl_->binary_pub.publish(octomap_msg(o.binary, true, frame, now));
  impl_->full_pub.publish(octomap_msg(o.full, false, frame, now));
}

void RosNode::publish_detections(const std::vector<CloudPoint>& points, double stamp_s) {
  std::lock_guard lock(impl_->publish_mutex);
  ros::Time stamp;
  try {
    stamp = rosbag_codec::to_ros_time(stamp_s);
  } catch (const std::invalid_argument&) {
    stamp = ros::Time::now();
  }
  impl_->detections_pub.publish(cloud_msg(points, impl_->options.map_frame, stamp));
}

void RosNode::publish_status(int level, const std::string& message,
                             const std::vector<std::pair<std::string, std::string>>& values) {
  diagnostic_msgs::DiagnosticArray a;
  a.header.stamp = ros::Time::now();
  diagnostic_msgs::DiagnosticStatus s;
  s.level = static_cast<std::int8_t>(std::clamp(level, 0, 2));
  s.name = "octo_server";
  s.hardware_id = "omniradar";
  s.message = message;
  for (const auto& [key, value] : values) {
    diagnostic_msgs::KeyValue kv;
    kv.key = key;
    kv.value = value;
    s.values.push_back(kv);
  }
  a.status.push_back(s);
  std::lock_guard lock(impl_->publish_mutex);
  impl_->status_pub.publish(a);
}

}  // namespace omni::ros_io
