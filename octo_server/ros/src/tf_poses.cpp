#include "octo_server/ros/tf_poses.hpp"

#include <chrono>

namespace omni {

TfPoses::TfPoses(const AppConfig& config, const std::vector<std::string>& ros_args, PoseStream& stream, LogLine info,
                 LogLine warn)
    : config_(config),
      stream_(stream),
      info_(std::move(info)),
      warn_(std::move(warn)),
      odom_filter_(config.bag.odom_duplicate_window_s) {
  ros_io::NodeOptions o;
  o.ros_args = ros_args;
  o.radar_and_map = false;
  o.odom_topic = config.bag.odom_topic;
  o.map_frame = config.bag.map_frame;
  o.odom_frame = config.bag.odom_frame;
  o.base_frame = config.ros.base_frame;
  ros_io::NodeHandlers h;
  h.on_odometry = [this](const OdometryRecord& odometry) { on_odometry(odometry); };
  h.info = info_;
  h.warn = warn_;
  node_ = std::make_unique<ros_io::RosNode>(o, std::move(h));
  node_->start();
  thread_ = std::thread([this] { run(); });
  if (info_)
    info_("ros: poses from tf for the kit: node " + node_->name() + " reads " + o.odom_topic + ", /tf, /tf_static; " +
          o.map_frame + " -> " + o.odom_frame + " -> " + o.base_frame);
}

TfPoses::~TfPoses() {
  stop_ = true;
  node_->interrupt();
  if (thread_.joinable()) thread_.join();
  node_->stop_spinning();
  node_.reset();
  stream_.close();
}

void TfPoses::on_odometry(const OdometryRecord& odometry) {
  Iso3 T;
  if (odom_filter_.check(odometry, T) != PoseVerdict::Accepted) {
    rejected_.fetch_add(1);
    return;
  }
  accepted_.fetch_add(1);
  OdometryRecord screened = odometry;
  screened.position = T.translation();
  screened.orientation = Eigen::Quaterniond(T.linear());
  node_->add_odometry(screened);
}

void TfPoses::run() {
  const std::string& map = config_.bag.map_frame;
  const std::string& odom = config_.bag.odom_frame;
  const std::string& base = config_.ros.base_frame;
  std::optional<double> last_s;
  std::uint64_t seen = node_->tf_generation();
  while (!stop_) {
    seen = node_->wait_tf(seen, std::chrono::steady_clock::now() + std::chrono::milliseconds(200));
    if (stop_) break;
    const std::optional<double> t = node_->newest_stamp(odom, base);
    if (!t || (last_s && *t <= *last_s)) continue;
    const ros_io::TfLookup T_odom_base = node_->lookup(odom, base, *t);
    if (T_odom_base.status != ros_io::TfStatus::Ok) continue;
    Iso3 T_map_odom = Iso3::Identity();
    const ros_io::TfLookup at = node_->lookup(map, odom, *t);
    if (at.status == ros_io::TfStatus::Ok) {
      T_map_odom = at.T;
    } else if (const ros_io::TfLookup latest = node_->lookup_latest(map, odom); latest.status == ros_io::TfStatus::Ok) {
      T_map_odom = latest.T;
    }
    const Iso3 T_map_base = T_map_odom * T_odom_base.T;
    PoseSample p;
    p.stamp_s = *t;
    p.frame_id = map;
    p.p_frame_base = T_map_base.translation();
    p.q_frame_base = Eigen::Quaterniond(T_map_base.linear()).normalized();
    if (stream_.add(p)) poses_.fetch_add(1);
    last_s = *t;
  }
}

LinkStatus TfPoses::link_status() const {
  LinkStatus s;
  s.connected = node_->ok();
  s.counters["poses_from_tf"] = poses_.load();
  s.counters["odometry_accepted"] = accepted_.load();
  s.counters["odometry_rejected"] = rejected_.load();
  s.counters["tf_messages"] = node_->tf_counters().tf_messages;
  return s;
}

}  // namespace omni
