// The node's subscriptions, tf buffer and services (C++17: ROS headers). Every message the node
// reads is taken as raw bytes (topic_tools::ShapeShifter), its type and MD5 checked against the
// project's definition, and decoded by the bag adapter's decoder, so topics and bags are read alike.
#include <octomap_msgs/BoundingBoxQuery.h>
#include <octomap_msgs/GetOctomap.h>
#include <ros/master.h>
#include <ros/ros.h>
#include <std_srvs/Empty.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <topic_tools/shape_shifter.h>

#include <algorithm>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>

#include "codec.hpp"
#include "node_impl.hpp"
#include "octo_server/ros/node.hpp"

namespace omni::ros_io {

namespace {

// A transform this much older than the newest of its edge means time jumped back (s).
constexpr double kJumpBack_s = 1.0;

Iso3 to_iso(const geometry_msgs::TransformStamped& ts) {
  const geometry_msgs::Transform& t = ts.transform;
  Iso3 T = Iso3::Identity();
  T.translation() = Vec3(t.translation.x, t.translation.y, t.translation.z);
  T.linear() =
      Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized().toRotationMatrix();
  return T;
}

}  // namespace

// ros::init once per process, with the command line's name:=value remappings.
void init_ros_once(const std::vector<std::string>& ros_args) {
  static std::once_flag once;
  std::call_once(once, [&] {
    std::vector<std::string> args{"octo_server"};
    args.insert(args.end(), ros_args.begin(), ros_args.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    int argc = static_cast<int>(argv.size());
    ros::init(argc, argv.data(), "octo_server", ros::init_options::NoSigintHandler);
  });
}

// One subscription of raw messages of an expected type (wrong ones are refused, not decoded).
struct RosNode::Impl::RawTopic {
  BagTopicKind kind;
  std::string topic;
  rosbag_codec::Decoder decoder;  // callbacks of one subscription never run concurrently
  bool is_static = false;
  BagMessage message;
  std::vector<std::uint8_t> bytes;
  ros::Subscriber subscriber;
  ros::WallTimer resubscribe;
  bool resubscribe_pending = false;  // guarded by Impl::mutex
};

RosNode::Impl::Impl(const NodeOptions& o, NodeHandlers h)
    : options(o), handlers(std::move(h)), buffer(ros::Duration(30.0)) {
  init_ros_once(o.ros_args);
  nh = std::make_unique<ros::NodeHandle>();
  pnh = std::make_unique<ros::NodeHandle>("~");
  if (o.radar_and_map) subscribe(BagTopicKind::Radar, o.radar_topic);
  subscribe(BagTopicKind::Odometry, o.odom_topic);
  subscribe(BagTopicKind::Tf, "/tf");
  subscribe(BagTopicKind::Tf, "/tf_static");
  if (o.radar_and_map) advertise();
  master_pid_seen = master_pid();
  master_timer = nh->createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { poll_master(); });
}

std::optional<int> RosNode::Impl::master_pid() const {
  XmlRpc::XmlRpcValue request, response, payload;
  request[0] = ros::this_node::getName();
  if (!ros::master::execute("getPid", request, response, payload, false)) return std::nullopt;
  if (payload.getType() != XmlRpc::XmlRpcValue::TypeInt) return std::nullopt;
  return static_cast<int>(payload);
}

void RosNode::Impl::poll_master() {
  const std::optional<int> pid = master_pid();
  const std::string uri = ros::master::getURI();
  if (!pid) {
    if (!master_up) return;
    master_up = false;
    {
      std::lock_guard lock(mutex);
      ++counters.master_lost;
    }
    if (handlers.warn)
      handlers.warn("ros: the master at " + uri +
                    " went away: mapping goes on with the connections that remain; the node registers again "
                    "when a master answers (master_lost)");
    return;
  }
  const bool same = master_up && master_pid_seen && *pid == *master_pid_seen;
  master_up = true;
  if (same) return;
  // Back, or replaced: a new master knows nothing of this node (roscpp does not register again).
  master_pid_seen = pid;
  register_again();
  {
    std::lock_guard lock(mutex);
    ++counters.master_registrations;
  }
  if (handlers.info)
    handlers.info("ros: the master at " + uri + " answers again (pid " + std::to_string(*pid) +
                  "): subscriptions, topics and services registered again (master_registrations)");
}

void RosNode::Impl::register_again() {
  {
    std::lock_guard lock(registration_mutex);
    for (const std::unique_ptr<RawTopic>& t : topics) {
      t->subscriber.shutdown();
      t->subscriber = subscriber_for(*t);
    }
  }
  if (options.radar_and_map) advertise(true);
  registrations.fetch_add(1);
}

void RosNode::Impl::subscribe(BagTopicKind kind, const std::string& topic) {
  auto raw = std::make_unique<RawTopic>();
  raw->kind = kind;
  raw->topic = topic;
  raw->is_static = topic == "/tf_static";
  raw->subscriber = subscriber_for(*raw);
  topics.push_back(std::move(raw));
}

ros::Subscriber RosNode::Impl::subscriber_for(RawTopic& r) {
  RawTopic* p = &r;
  boost::function<void(const ros::MessageEvent<topic_tools::ShapeShifter const>&)> cb =
      [this, p](const ros::MessageEvent<topic_tools::ShapeShifter const>& event) { on_raw(*p, event); };
  // Any type ("*"): each message's type is checked in on_raw. tf_static is latched by its
  // publishers, so a late subscriber still gets it.
  return nh->subscribe<topic_tools::ShapeShifter>(r.topic, static_cast<std::uint32_t>(options.queue_messages), cb,
                                                  ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
}

void RosNode::Impl::resubscribe_later(RawTopic& r) {
  // roscpp fixes a "*" subscription's MD5 to its first publisher's: after a publisher of another
  // type, publishers of the right type would refuse the node. A fresh subscription a second later
  // (one pending at a time) accepts them again.
  std::lock_guard lock(mutex);
  if (r.resubscribe_pending) return;
  r.resubscribe_pending = true;
  RawTopic* p = &r;
  r.resubscribe = nh->createWallTimer(
      ros::WallDuration(1.0),
      [this, p](const ros::WallTimerEvent&) {
        {
          std::lock_guard r(registration_mutex);
          p->subscriber.shutdown();
          p->subscriber = subscriber_for(*p);
        }
        std::lock_guard l(mutex);
        p->resubscribe_pending = false;
      },
      true);
}

void RosNode::Impl::on_raw(RawTopic& r, const ros::MessageEvent<topic_tools::ShapeShifter const>& event) {
  const auto arrived = std::chrono::steady_clock::now();
  const topic_tools::ShapeShifter& msg = *event.getConstMessage();
  const RosMessageType& want = ros_message_type(r.kind);
  if (msg.getDataType() != want.datatype || msg.getMD5Sum() != want.md5sum) {
    const std::string reason = "refusing " + r.topic + " from " + event.getPublisherName() + ": its type is " +
                               msg.getDataType() + " [" + msg.getMD5Sum() + "], not " + want.datatype + " [" +
                               want.md5sum + "]";
    if (r.kind == BagTopicKind::Radar) {
      if (handlers.on_refused) handlers.on_refused(reason);
    } else {
      warn_once("refused:" + r.topic + ":" + event.getPublisherName(), reason);
    }
    resubscribe_later(r);
    return;
  }
  r.bytes.resize(msg.size());
  ros::serialization::OStream out(r.bytes.data(), static_cast<std::uint32_t>(r.bytes.size()));
  msg.write(out);
  if (!r.decoder.decode(r.kind, r.bytes.data(), static_cast<std::uint32_t>(r.bytes.size()), r.message)) {
    if (r.kind == BagTopicKind::Radar && handlers.on_refused)
      handlers.on_refused("refusing a message on " + r.topic + " from " + event.getPublisherName() +
                          ": its bytes are not a whole " + want.datatype);
    return;
  }
  switch (r.kind) {
    case BagTopicKind::Radar:
      if (handlers.on_echo) handlers.on_echo(std::move(r.message.echo), arrived);
      r.message.echo = RadarEcho();
      break;
    case BagTopicKind::Odometry: {
      std::lock_guard lock(mutex);
      ++counters.odometry_messages;
    }
      if (handlers.on_odometry) handlers.on_odometry(r.message.odometry);
      break;
    case BagTopicKind::Tf:
      add_transforms(r.message.transforms, r.is_static, event.getPublisherName());
      break;
    case BagTopicKind::Map:
      break;
  }
}

void RosNode::Impl::add_transforms(const std::vector<TransformRecord>& transforms, bool is_static,
                                   const std::string& authority) {
  {
    std::lock_guard lock(mutex);
    ++counters.tf_messages;
  }
  for (const TransformRecord& t : transforms) {
    if (t.frame_id == options.odom_frame && t.child_frame_id == options.base_frame) odom_from_tf = true;
    insert(t, is_static, authority);
  }
  bump();
}

bool RosNode::Impl::insert(const TransformRecord& t, bool is_static, const std::string& authority) {
  bool clear = false;
  {
    std::lock_guard lock(mutex);
    const std::string edge = t.frame_id + " -> " + t.child_frame_id;
    const auto seen = newest_stamp.find(edge);
    if (!is_static && seen != newest_stamp.end() && t.stamp_s < seen->second - kJumpBack_s) {
      // A restarted rosbag play (or a robot's clock reset): tf2 would ignore data this far
      // behind its newest, so the buffer starts afresh (static transforms kept), as a tf listener
      // does on a jump back in time.
      ++counters.tf_stamps_backwards;
      ++counters.tf_buffer_clears;
      warn_once_locked("backwards:" + edge, "tf " + edge + " jumped back in time from " + std::to_string(seen->second) +
                                                " s to " + std::to_string(t.stamp_s) +
                                                " s (a restarted rosbag play?): the tf buffer is cleared "
                                                "(tf_buffer_clears) and mapping continues");
      newest_stamp.clear();
      clear = true;
    }
    auto [it, fresh] = newest_stamp.try_emplace(edge, t.stamp_s);
    if (!fresh) it->second = std::max(it->second, t.stamp_s);
    known_frames.insert(t.frame_id);
    known_frames.insert(t.child_frame_id);
    if (t.frame_id == options.map_frame && t.child_frame_id == options.odom_frame && !first_map_odom) {
      Iso3 T;
      if (to_isometry(t, T)) first_map_odom = T;
    }
  }
  if (clear) {
    buffer.clear();
    std::vector<std::pair<TransformRecord, std::string>> kept;
    {
      std::lock_guard lock(mutex);
      kept = statics;
    }
    for (const auto& [s, who] : kept) {
      try {
        buffer.setTransform(rosbag_codec::to_ros_transform(s), who, true);
      } catch (const std::exception&) {
      }
    }
  }
  bool ok = false;
  try {
    ok = buffer.setTransform(rosbag_codec::to_ros_transform(t), authority, is_static);
  } catch (const std::exception&) {
    ok = false;
  }
  std::lock_guard lock(mutex);
  if (!ok) {
    ++counters.tf_rejected;
  } else if (is_static) {
    const auto same = std::find_if(statics.begin(), statics.end(), [&](const auto& k) {
      return k.first.frame_id == t.frame_id && k.first.child_frame_id == t.child_frame_id;
    });
    if (same != statics.end())
      *same = {t, authority};
    else
      statics.emplace_back(t, authority);
  }
  return ok;
}

void RosNode::Impl::bump() {
  {
    std::lock_guard lock(wait_mutex);
    ++generation;
  }
  tf_added.notify_all();
}

void RosNode::Impl::warn_once(const std::string& key, const std::string& line) {
  std::lock_guard lock(mutex);
  warn_once_locked(key, line);
}

void RosNode::Impl::warn_once_locked(const std::string& key, const std::string& line) {
  if (!warned.insert(key).second) return;
  if (handlers.warn) handlers.warn(line);
}

RosNode::RosNode(const NodeOptions& options, NodeHandlers handlers)
    : impl_(std::make_unique<Impl>(options, std::move(handlers))) {}

RosNode::~RosNode() {
  interrupt();
  if (impl_->spinner) impl_->spinner->stop();
  impl_->master_timer.stop();
  impl_->topics.clear();
  impl_->services.clear();
  impl_->nh.reset();
  impl_->pnh.reset();
  ros::shutdown();
}

void RosNode::set_map_handlers(std::function<void()> on_reset,
                               std::function<std::size_t(const Vec3&, const Vec3&)> on_clear_bbx,
                               std::function<OctomapBlob(bool)> get_octomap) {
  impl_->handlers.on_reset = std::move(on_reset);
  impl_->handlers.on_clear_bbx = std::move(on_clear_bbx);
  impl_->handlers.get_octomap = std::move(get_octomap);
}

void RosNode::start() {
  if (impl_->spinner) return;
  impl_->spinner = std::make_unique<ros::AsyncSpinner>(2);
  impl_->spinner->start();
}

void RosNode::stop_spinning() {
  if (impl_->spinner) impl_->spinner->stop();
}

bool RosNode::ok() const {
  return ros::ok();
}

void RosNode::add_odometry(const OdometryRecord& odometry) {
  if (impl_->odom_from_tf) {
    std::lock_guard lock(impl_->mutex);
    ++impl_->counters.odometry_from_tf;
    return;
  }
  TransformRecord t = odometry;
  t.frame_id = impl_->options.odom_frame;
  t.child_frame_id = impl_->options.base_frame;
  impl_->insert(t, false, "odometry");
  impl_->bump();
}

TfLookup RosNode::lookup(const std::string& parent, const std::string& child, double t_s) const {
  ros::Time at;
  try {
    at = rosbag_codec::to_ros_time(t_s);
    if (at.isZero()) at = ros::Time(0, 1);  // tf2 reads time 0 as "the latest"
  } catch (const std::invalid_argument&) {
    return {TfStatus::Past, Iso3::Identity()};
  }
  try {
    return {TfStatus::Ok, to_iso(impl_->buffer.lookupTransform(parent, child, at))};
  } catch (const tf2::ExtrapolationException&) {
    try {
      const geometry_msgs::TransformStamped latest = impl_->buffer.lookupTransform(parent, child, ros::Time(0));
      return {at > latest.header.stamp ? TfStatus::Future : TfStatus::Past, Iso3::Identity()};
    } catch (const tf2::TransformException&) {
      return {TfStatus::Unknown, Iso3::Identity()};
    }
  } catch (const tf2::TransformException&) {
    return {TfStatus::Unknown, Iso3::Identity()};
  }
}

TfLookup RosNode::lookup_latest(const std::string& parent, const std::string& child) const {
  try {
    return {TfStatus::Ok, to_iso(impl_->buffer.lookupTransform(parent, child, ros::Time(0)))};
  } catch (const tf2::TransformException&) {
    return {TfStatus::Unknown, Iso3::Identity()};
  }
}

std::optional<Iso3> RosNode::first_map_odom() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->first_map_odom;
}

std::optional<double> RosNode::newest_stamp(const std::string& parent, const std::string& child) const {
  std::lock_guard lock(impl_->mutex);
  const auto it = impl_->newest_stamp.find(parent + " -> " + child);
  if (it == impl_->newest_stamp.end()) return std::nullopt;
  return it->second;
}

bool RosNode::frame_known(const std::string& frame) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->known_frames.count(frame) > 0;
}

std::uint64_t RosNode::tf_generation() const {
  std::lock_guard lock(impl_->wait_mutex);
  return impl_->generation;
}

std::uint64_t RosNode::wait_tf(std::uint64_t seen, std::chrono::steady_clock::time_point until) const {
  std::unique_lock lock(impl_->wait_mutex);
  impl_->tf_added.wait_until(lock, until, [&] { return impl_->generation != seen || impl_->interrupted; });
  return impl_->generation;
}

void RosNode::interrupt() {
  {
    std::lock_guard lock(impl_->wait_mutex);
    impl_->interrupted = true;
  }
  impl_->tf_added.notify_all();
}

TfCounters RosNode::tf_counters() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->counters;
}

long RosNode::registrations() const {
  return impl_->registrations.load();
}

std::string RosNode::name() const {
  return ros::this_node::getName();
}

std::vector<std::pair<std::string, std::string>> message_md5s() {
  namespace mt = ros::message_traits;
  return {
      {mt::DataType<omniradar::RadarEcho>::value(), mt::MD5Sum<omniradar::RadarEcho>::value()},
      {mt::DataType<octomap_msgs::Octomap>::value(), mt::MD5Sum<octomap_msgs::Octomap>::value()},
      {ros::service_traits::DataType<octomap_msgs::GetOctomap>::value(),
       ros::service_traits::MD5Sum<octomap_msgs::GetOctomap>::value()},
      {ros::service_traits::DataType<octomap_msgs::BoundingBoxQuery>::value(),
       ros::service_traits::MD5Sum<octomap_msgs::BoundingBoxQuery>::value()},
  };
}

}  // namespace omni::ros_io
