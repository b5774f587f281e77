// `octo_server --source ros` against a real ROS 1 master (Debian's rosmaster on a free port, its own
// ROS_MASTER_URI and ROS_HOME): a bag recorded from the simulator is played with Debian's
// `rosbag play`, and a rospy probe (tests/support/ros_probe.py) reads what the node publishes and
// calls its services. Every process is killed at the end of its test, also when an assertion fails.

#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "octo_server/map/options.hpp"
#include "octo_server/map/slice.hpp"
#include "octo_server/ros/node.hpp"
#include "support/process_helper.hpp"
#include "support/ros_master.hpp"

namespace omni {
namespace {

namespace fs = std::filesystem;

const std::string kServer = std::string(OMNI_BINARY_DIR) + "/octo_server/apps/octo_server";
const std::string kProbe = std::string(OMNI_SOURCE_DIR) + "/tests/support/ros_probe.py";
const std::string kConfig = std::string(OMNI_SOURCE_DIR) + "/config/default.yaml";
// The raw-level simulator at 1 ms sweeps every 20 ms: a 20 s drive in a bag of about 1000 sweeps.
const std::vector<std::string> kRaw = {"--set", "sim.level=raw",          "--set", "radar.t_sweep_s=0.001",
                                       "--set", "sim.sweep_period_s=0.02"};
constexpr double kLong_s = 600.0;  // generous: a loaded 2-core machine; never a speed limit

// A fresh folder for the running test's files, named after it.
std::string test_folder() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir =
      fs::path(OMNI_BINARY_DIR) / "test_data" / (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

// Runs a program to its end (output into `log`); its exit status, -1 on a timeout or a signal.
int run(const std::vector<std::string>& argv, const std::string& log, double timeout_s = kLong_s) {
  test::ChildProcess p(argv, log);
  return p.wait(timeout_s);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

nlohmann::json read_json(const std::string& path) {
  return nlohmann::json::parse(read_text(path));
}

std::unique_ptr<octomap::OcTree> read_ot(const std::string& path) {
  std::unique_ptr<octomap::AbstractOcTree> t(octomap::AbstractOcTree::read(path));
  auto* tree = dynamic_cast<octomap::OcTree*>(t.get());
  if (!tree) return nullptr;
  t.release();
  // .ot files do not hold the occupancy threshold: the map's (default.yaml keeps MapOptions').
  tree->setOccupancyThres(MapOptions().occupancy_thresh);
  return std::unique_ptr<octomap::OcTree>(tree);
}

using Key3 = std::tuple<unsigned, unsigned, unsigned>;
using Key2 = std::pair<unsigned, unsigned>;

Key3 key_of(const octomap::OcTree& t, double x, double y, double z) {
  const octomap::OcTreeKey k = t.coordToKey(x, y, z);
  return {k[0], k[1], k[2]};
}

// Centres of the occupied leaves of `tree` pruned (as the node publishes it), as max-depth keys.
std::set<Key3> occupied_leaf_keys(const octomap::OcTree& tree) {
  octomap::OcTree pruned(tree);
  pruned.prune();
  std::set<Key3> keys;
  for (auto it = pruned.begin_leafs(); it != pruned.end_leafs(); ++it)
    if (pruned.isNodeOccupied(*it)) keys.insert(key_of(pruned, it.getX(), it.getY(), it.getZ()));
  return keys;
}

std::set<Key2> occupied_slice_keys(const octomap::OcTree& tree) {
  const SliceGrid s = make_slice(tree, 0.0, 0.5);  // default.yaml's map.slice_z_min_m / _max_m
  std::set<Key2> keys;
  for (int iy = 0; iy < s.height; ++iy)
    for (int ix = 0; ix < s.width; ++ix)
      if (s.at(ix, iy) == SliceGrid::kOccupied) {
        const Vec2 c = s.center(ix, iy);
        const Key3 k = key_of(tree, c.x(), c.y(), 0.0);
        keys.insert({std::get<0>(k), std::get<1>(k)});
      }
  return keys;
}

template <class Set>
double jaccard(const Set& a, const Set& b) {
  std::size_t both = 0;
  for (const auto& k : a) both += b.count(k);
  const std::size_t any = a.size() + b.size() - both;
  return any == 0 ? 1.0 : static_cast<double>(both) / static_cast<double>(any);
}

// A master of its own, the recorded bag and its offline map; the node and the tools as children.
class RosNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test_folder();
    port_ = test::free_tcp_port();
    ASSERT_NE(port_, 0);
    test::use_ros_master(port_, dir_);
    ASSERT_NO_FATAL_FAILURE(start_master());
  }

  // rosmaster on port_, waiting until it listens.
  void start_master() {
    std::string why;
    master_ = test::start_rosmaster(port_, dir_ + "/master" + std::to_string(++masters_) + ".log", why);
    ASSERT_TRUE(master_) << why;
  }

  void TearDown() override {
    // Children first, the master last (ChildProcess kills and reaps what still runs).
    tools_.clear();
    node_.reset();
    master_.reset();
  }

  // Records the simulated drive as a bag (octo_server --record) and maps the bag offline.
  void record_bag() {
    std::vector<std::string> rec = {kServer, "--config", kConfig, "--out", dir_ + "/sim", "--record", bag()};
    rec.insert(rec.end(), kRaw.begin(), kRaw.end());
    ASSERT_EQ(run(rec, dir_ + "/record.log"), 0) << read_text(dir_ + "/record.log");
    std::vector<std::string> off = {kServer,        "--config", kConfig,         "--source",
                                    "bag:" + bag(), "--out",    offline_prefix()};
    off.insert(off.end(), kRaw.begin(), kRaw.end());
    ASSERT_EQ(run(off, dir_ + "/offline.log"), 0) << read_text(dir_ + "/offline.log");
  }

  void start_node() {
    std::vector<std::string> argv = {
        kServer, "--config", kConfig, "--source", "ros", "--out", dir_ + "/live", "--set", "ros.publish_rate_hz=5"};
    argv.insert(argv.end(), kRaw.begin(), kRaw.end());
    node_ = std::make_unique<test::ChildProcess>(argv, dir_ + "/node.log");
    ASSERT_GT(node_->pid(), 0);
    ASSERT_TRUE(node_->wait_for_log("ros: node (/octo_server) running", kLong_s)) << node_->log();
  }

  // rosbag play (the real tool) with `extra` options, waiting 2 s after advertising so the node's
  // subscriptions connect; then, unless !flush, the node's next flush once the radar topic is idle
  // (ros.flush_idle_s).
  void play_bag(const std::string& rate, const std::vector<std::string>& extra = {}, bool flush = true) {
    const long flushes = count_in_log(kFlushed);
    std::vector<std::string> argv = {"/usr/bin/rosbag", "play", bag(), "-q", "-d", "2", "-r", rate};
    argv.insert(argv.end(), extra.begin(), extra.end());  // last: --topics takes the rest
    const std::string log = dir_ + "/play" + std::to_string(++plays_) + ".log";
    ASSERT_EQ(run(argv, log), 0) << read_text(log);
    if (!flush) return;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(kLong_s);
    while (count_in_log(kFlushed) <= flushes) {
      ASSERT_LT(std::chrono::steady_clock::now(), end) << node_->log();
      ASSERT_EQ(node_->wait(0.05), -1) << "the node ended: " << node_->log();
    }
  }

  // Lines of the node's log matching `pattern`.
  long count_in_log(const std::string& pattern) const {
    const std::string text = node_->log();
    const std::regex re(pattern);
    return std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator());
  }

  // base_footprint -> radar on /tf_static, latched by `rostopic pub` (the configuration's mount).
  void publish_radar_mount() {
    test::ChildProcess& pub =
        tool({"/usr/bin/rostopic", "pub", "/tf_static", "tf2_msgs/TFMessage",
              "{transforms: [{header: {frame_id: base_footprint}, child_frame_id: radar, transform: {translation: "
              "{x: 0.0, y: 0.1, z: 0.2}, rotation: {x: 0.0, y: 0.0, z: 0.7071067811865476, w: 0.7071067811865476}}}]}"},
             "tf_static");
    ASSERT_TRUE(pub.wait_for_log("(publishing and latching)", kLong_s)) << pub.log();
  }

  static constexpr const char* kFlushed = "pipeline flushed after [0-9]+ sweeps";
  int plays_ = 0;

  // The probe's capture of the settled map (ros_probe.py capture).
  nlohmann::json capture(const std::string& name, double newer_than = 0.0) {
    const std::string prefix = dir_ + "/" + name;
    const int rc = run({"/usr/bin/python3", kProbe, "capture", prefix, "--settle", "3", "--newer-than",
                        std::to_string(newer_than), "--timeout", std::to_string(kLong_s)},
                       prefix + ".log");
    EXPECT_EQ(rc, 0) << read_text(prefix + ".log") << "\nnode:\n" << node_->log();
    if (rc != 0) return nullptr;
    return read_json(prefix + ".json");
  }

  test::ChildProcess& tool(const std::vector<std::string>& argv, const std::string& name) {
    tools_.push_back(std::make_unique<test::ChildProcess>(argv, dir_ + "/" + name + ".log"));
    return *tools_.back();
  }

  std::string bag() const { return dir_ + "/sim.bag"; }
  std::string offline_prefix() const { return dir_ + "/offline"; }

  std::string dir_;
  std::uint16_t port_ = 0;
  int masters_ = 0;
  std::unique_ptr<test::ChildProcess> master_, node_;
  std::vector<std::unique_ptr<test::ChildProcess>> tools_;
};

std::set<Key3> cloud_keys(const octomap::OcTree& t, const nlohmann::json& cloud) {
  std::set<Key3> keys;
  for (const auto& p : cloud) keys.insert(key_of(t, p[0].get<double>(), p[1].get<double>(), p[2].get<double>()));
  return keys;
}

std::set<Key2> grid_keys(const octomap::OcTree& t, const nlohmann::json& cells) {
  std::set<Key2> keys;
  for (const auto& c : cells) {
    const Key3 k = key_of(t, c[0].get<double>(), c[1].get<double>(), 0.0);
    keys.insert({std::get<0>(k), std::get<1>(k)});
  }
  return keys;
}

TEST(RosMessages, ShippedOctomapMsgsCarryOctomapMsgsMd5s) {
  const std::string dir = test_folder();
  const std::string log = dir + "/md5s.log", out = dir + "/md5s.json";
  ASSERT_EQ(std::system(("/usr/bin/python3 " + kProbe + " md5s > " + out + " 2> " + log).c_str()), 0) << read_text(log);
  const nlohmann::json genmsg = read_json(out);  // what genmsg computes from the shipped files
  std::map<std::string, std::string> node;
  for (const auto& [type, md5] : ros_io::message_md5s()) node[type] = md5;
  EXPECT_EQ(node.at("octomap_msgs/Octomap"), "9a45536b45c5e409cd49f04bb2d9999f");  // the contract's
  EXPECT_EQ(node.at("omniradar/RadarEcho"), "f452cab5a434d664e23178fbbb3e03ad");
  for (const char* type : {"octomap_msgs/Octomap", "octomap_msgs/GetOctomap", "octomap_msgs/BoundingBoxQuery"})
    EXPECT_EQ(node.at(type), genmsg.at(type).get<std::string>()) << type;
}

// The whole interface on one played bag: wrong radar type refused while running, the published
// map in the map frame agreeing with the offline map, octomap_binary read back by OctoMap, clear_bbx,
// reset, and rosnode kill saving the map.
TEST_F(RosNodeTest, PlayedBagMatchesOfflineMapAndServicesWork) {
  ASSERT_NO_FATAL_FAILURE(record_bag());
  // The radar's mount from /tf_static (the configuration's values: the map must match the offline one).
  ASSERT_NO_FATAL_FAILURE(publish_radar_mount());
  ASSERT_NO_FATAL_FAILURE(start_node());

  // A radar topic of another type: refused with a clear line, the node keeps running.
  test::ChildProcess& wrong =
      tool({"/usr/bin/rostopic", "pub", "-r", "5", "/omniradar_node/radar_raw", "std_msgs/String", "data: not radar"},
           "wrong_type");
  ASSERT_TRUE(
      node_->wait_for_log("(refusing /omniradar_node/radar_raw from /\\S+: its type is std_msgs/String "
                          "\\[[0-9a-f]{32}\\], not omniradar/RadarEcho \\[f452cab5a434d664e23178fbbb3e03ad\\])",
                          kLong_s))
      << node_->log();
  wrong.signal(SIGINT);
  wrong.wait(kLong_s);
  ASSERT_EQ(node_->wait(0.0), -1) << "the node ended: " << node_->log();

  ASSERT_NO_FATAL_FAILURE(play_bag("2"));
  EXPECT_EQ(count_in_log("radar mount from tf base_footprint -> radar: x 0.000 y 0.100 z 0.200 m, yaw 90.0 "
                         "pitch -?0.0 roll -?0.0 deg"),
            1)
      << node_->log();
  const nlohmann::json cap = capture("settled");
  ASSERT_FALSE(cap.is_null());
  EXPECT_EQ(cap["grid_frame"], "map");
  EXPECT_EQ(cap["cloud_frame"], "map");
  EXPECT_EQ(cap["binary_frame"], "map");
  EXPECT_EQ(cap["service_frame"], "map");
  EXPECT_EQ(cap["binary_id"], "OcTree");
  EXPECT_TRUE(cap["binary_is_binary"].get<bool>());
  EXPECT_EQ(cap["status"]["frames_dropped"], "0");
  EXPECT_NE(cap["status"]["radar_refused"], "0");

  const std::unique_ptr<octomap::OcTree> offline = read_ot(offline_prefix() + ".ot");
  ASSERT_TRUE(offline);
  const std::set<Key2> offline_grid = occupied_slice_keys(*offline);
  const std::set<Key3> offline_cloud = occupied_leaf_keys(*offline);
  ASSERT_GT(offline_grid.size(), 20u);
  const std::set<Key2> live_grid = grid_keys(*offline, cap["grid_occupied"]);
  const std::set<Key3> live_cloud = cloud_keys(*offline, cap["cloud"]);
  const double j_grid = jaccard(live_grid, offline_grid), j_cloud = jaccard(live_cloud, offline_cloud);
  RecordProperty("jaccard_projected_map", std::to_string(j_grid));
  RecordProperty("jaccard_point_cloud", std::to_string(j_cloud));
  EXPECT_GE(j_grid, 0.95) << live_grid.size() << " live vs " << offline_grid.size() << " offline cells";
  EXPECT_GE(j_cloud, 0.95) << live_cloud.size() << " live vs " << offline_cloud.size() << " offline voxels";

  // octomap_binary (topic and service) read back with OctoMap: the published cloud's tree.
  const std::string topic_bytes = read_text(dir_ + "/settled_topic.bin");
  EXPECT_EQ(topic_bytes, read_text(dir_ + "/settled_service.bin"));
  octomap::OcTree readback(cap["binary_resolution"].get<double>());
  std::istringstream in(topic_bytes);
  ASSERT_TRUE(readback.readBinaryData(in));
  std::set<Key3> readback_keys;
  for (auto it = readback.begin_leafs(); it != readback.end_leafs(); ++it)
    if (readback.isNodeOccupied(*it)) readback_keys.insert(key_of(readback, it.getX(), it.getY(), it.getZ()));
  EXPECT_EQ(readback_keys, live_cloud);

  // clear_bbx over the lower half (in x) of the occupied cells: none left in it, the rest kept.
  double x_lo = 1e9, x_hi = -1e9;
  for (const auto& c : cap["grid_occupied"])
    x_lo = std::min(x_lo, c[0].get<double>()), x_hi = std::max(x_hi, c[0].get<double>());
  const double x_mid = 0.5 * (x_lo + x_hi);
  auto count_in = [&](const nlohmann::json& cells, bool inside) {
    long n = 0;
    for (const auto& c : cells) n += ((c[0].get<double>() <= x_mid) == inside);
    return n;
  };
  ASSERT_GT(count_in(cap["grid_occupied"], true), 0);
  const double t_clear = test::wall_now_s();
  ASSERT_EQ(run({"/usr/bin/python3", kProbe, "clear_bbx", std::to_string(x_lo - 1.0), "-20", "-5",
                 std::to_string(x_mid), "20", "5"},
                dir_ + "/clear.log"),
            0)
      << read_text(dir_ + "/clear.log") << node_->log();
  const nlohmann::json cleared = capture("cleared", t_clear);
  ASSERT_FALSE(cleared.is_null());
  EXPECT_EQ(count_in(cleared["grid_occupied"], true), 0);
  EXPECT_EQ(count_in(cleared["grid_occupied"], false), count_in(cap["grid_occupied"], false));
  EXPECT_TRUE(node_->wait_for_log("(~clear_bbx: [1-9][0-9]* voxels cleared)", kLong_s)) << node_->log();

  // rosservice call /octo_server/reset (the real tool): the map is empty.
  const double t_reset = test::wall_now_s();
  ASSERT_EQ(run({"/usr/bin/rosservice", "call", "/octo_server/reset"}, dir_ + "/reset.log"), 0)
      << read_text(dir_ + "/reset.log");
  const nlohmann::json reset = capture("reset", t_reset);
  ASSERT_FALSE(reset.is_null());
  EXPECT_TRUE(reset["grid_occupied"].empty());
  EXPECT_TRUE(reset["cloud"].empty());

  // rosnode kill: the node saves and exits 0.
  ASSERT_EQ(run({"/usr/bin/rosnode", "kill", "/octo_server"}, dir_ + "/kill.log"), 0) << read_text(dir_ + "/kill.log");
  EXPECT_EQ(node_->wait(kLong_s), 0) << node_->log();
  EXPECT_NE(node_->log().find("the node was shut down"), std::string::npos) << node_->log();
  for (const char* suffix : {".bt", ".ot", ".pcd", "_slice.pgm", "_slice.yaml", "_report.json", ".html"})
    EXPECT_TRUE(fs::exists(dir_ + "/live" + suffix)) << suffix;
}

// SIGINT saves: the saved (flushed) map of the played bag against the offline map of the bag; and
// ~detections carried every mapped detection's point, in the map frame, in voxels the map holds.
TEST_F(RosNodeTest, SigintSavesTheMapOfAPlayedBagAndDetectionsCarryItsPoints) {
  ASSERT_NO_FATAL_FAILURE(record_bag());
  ASSERT_NO_FATAL_FAILURE(start_node());
  test::ChildProcess& probe =
      tool({"/usr/bin/python3", kProbe, "detections", dir_ + "/detections.json", "--timeout", std::to_string(kLong_s)},
           "detections");
  ASSERT_TRUE(probe.wait_for_log("(detections: connected)", kLong_s)) << probe.log();
  ASSERT_NO_FATAL_FAILURE(play_bag("2"));
  EXPECT_EQ(count_in_log("radar mount from the configuration \\(radar.mount: x 0.000 y 0.100 z 0.200 m, yaw 90.0"), 1)
      << node_->log();
  const nlohmann::json settled = capture("settled");
  ASSERT_FALSE(settled.is_null());
  probe.signal(SIGINT);
  ASSERT_EQ(probe.wait(kLong_s), 0) << probe.log();
  node_->signal(SIGINT);
  ASSERT_EQ(node_->wait(kLong_s), 0) << node_->log();
  const std::unique_ptr<octomap::OcTree> offline = read_ot(offline_prefix() + ".ot");
  const std::unique_ptr<octomap::OcTree> saved = read_ot(dir_ + "/live.ot");
  ASSERT_TRUE(offline && saved);
  const double j = jaccard(occupied_leaf_keys(*saved), occupied_leaf_keys(*offline));
  RecordProperty("jaccard_saved_vs_offline", std::to_string(j));
  EXPECT_GE(j, 0.95);
  const nlohmann::json report = read_json(dir_ + "/live_report.json");
  EXPECT_EQ(report["live"]["dropped"], 0);
  EXPECT_EQ(report["source_counts"]["sweeps_tf_timeout"], 0);
  EXPECT_GT(report["source_counts"]["sweeps_mapped"].get<double>(), 500);

  const nlohmann::json det = read_json(dir_ + "/detections.json");
  EXPECT_EQ(det["frames"], nlohmann::json::array({"map"}));
  EXPECT_EQ(det["fields"], nlohmann::json::parse(R"([["x", "y", "z", "intensity"]])"));
  EXPECT_GT(det["messages"].get<long>(), 10);
  // Every detection the pipeline mapped, once: the node's count, and the report's.
  const long points = static_cast<long>(det["points"].size());
  EXPECT_EQ(std::to_string(points), settled["status"]["detections_points"].get<std::string>());
  EXPECT_EQ(points, report["counts"]["mapped"].get<long>());
  EXPECT_EQ(points, report["live"]["detections_points"].get<long>());
  long known = 0, positive = 0;
  for (const auto& p : det["points"]) {
    known += offline->search(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()) != nullptr;
    positive += p[3].get<double>() > 0.0;
  }
  EXPECT_GE(known, points * 99 / 100) << "detection points outside the offline map's known voxels";
  EXPECT_EQ(positive, points);
  // Stamped in data time (the bag's), in order.
  std::vector<double> stamps = det["stamps"].get<std::vector<double>>();
  EXPECT_TRUE(std::is_sorted(stamps.begin(), stamps.end()));
}

// Bad input that keeps the node mapping and loses nothing mapped: transforms missing for longer than
// ros.tf_timeout_s (the radar topic played alone), then `rosbag play` restarted (stamps jump back:
// the tf buffer is cleared, a new stream is mapped).
TEST_F(RosNodeTest, TfGapAndRestartedPlayKeepTheMapAndMappingContinues) {
  ASSERT_NO_FATAL_FAILURE(record_bag());
  ASSERT_NO_FATAL_FAILURE(start_node());
  ASSERT_NO_FATAL_FAILURE(play_bag("2", {"-u", "10"}));  // the drive's first 10 s, with tf
  const nlohmann::json first = capture("first");
  ASSERT_FALSE(first.is_null());
  const long mapped_first = std::stol(first["status"]["sweeps_mapped"].get<std::string>());
  ASSERT_GT(mapped_first, 300);
  ASSERT_GT(first["grid_occupied"].size(), 10u);

  // The rest of the drive without odometry or tf: every sweep waits ros.tf_timeout_s, is dropped
  // and counted; the reason is logged once; the map keeps what it had.
  const double t_gap = test::wall_now_s();
  ASSERT_NO_FATAL_FAILURE(play_bag("2", {"-s", "11", "--topics", "/omniradar_node/radar_raw"}, false));
  const nlohmann::json gap = capture("gap", t_gap);
  ASSERT_FALSE(gap.is_null());
  ASSERT_EQ(node_->wait(0.0), -1) << "the node ended: " << node_->log();
  EXPECT_GT(std::stol(gap["status"]["sweeps_tf_timeout"].get<std::string>()), 200);
  EXPECT_EQ(count_in_log("no odom -> base_footprint at a sweep's stamp within ros.tf_timeout_s"), 1) << node_->log();
  EXPECT_EQ(gap["grid_occupied"], first["grid_occupied"]);
  EXPECT_EQ(gap["cloud"], first["cloud"]);
  EXPECT_NE(gap["status_message"].get<std::string>().find("problems"), std::string::npos);

  // rosbag play restarted from the beginning: tf and radar stamps jump back; the tf buffer is
  // cleared and the whole drive is mapped again on top of the map.
  const double t_again = test::wall_now_s();
  ASSERT_NO_FATAL_FAILURE(play_bag("2"));
  const nlohmann::json again = capture("again", t_again);
  ASSERT_FALSE(again.is_null());
  const nlohmann::json& st = again["status"];
  EXPECT_GE(std::stol(st["tf_buffer_clears"].get<std::string>()), 1);
  EXPECT_EQ(st["stream_restarts"], "1");
  EXPECT_EQ(st["odometry_restarts"], "1");
  EXPECT_EQ(st["mapping_errors"], "0");
  EXPECT_EQ(st["frames_dropped"], "0");
  EXPECT_GT(std::stol(st["sweeps_mapped"].get<std::string>()) - mapped_first, 900);
  EXPECT_EQ(count_in_log("radar stamps jumped back in time"), 1) << node_->log();
  EXPECT_EQ(count_in_log("odometry on /odom jumped back in time"), 1) << node_->log();
  EXPECT_GE(count_in_log("tf \\S+ -> \\S+ jumped back in time .* the tf buffer is cleared"), 1) << node_->log();
  // Cells by their centres in half cells (the grid's origin moves as the map grows).
  const double half = 0.5 * first["grid_resolution"].get<double>();
  auto cells = [&](const nlohmann::json& occupied) {
    std::set<std::pair<long, long>> out;
    for (const auto& c : occupied)
      out.insert({std::lround(c[0].get<double>() / half), std::lround(c[1].get<double>() / half)});
    return out;
  };
  const std::set<std::pair<long, long>> before = cells(first["grid_occupied"]), after = cells(again["grid_occupied"]);
  long kept = 0;
  for (const auto& c : before) kept += after.count(c);
  EXPECT_GE(kept, static_cast<long>(before.size()) * 95 / 100) << kept << " of " << before.size();
  EXPECT_GT(after.size(), before.size());  // the drive's second half too
}

// The master goes away mid-run and a new one starts on its port: the node logs it once, registers
// everything again, and the rest of the drive played then is mapped on top of what it had.
TEST_F(RosNodeTest, NodeRegistersAgainWithANewMasterAndKeepsMapping) {
  ASSERT_NO_FATAL_FAILURE(record_bag());
  ASSERT_NO_FATAL_FAILURE(start_node());
  ASSERT_NO_FATAL_FAILURE(play_bag("2", {"-u", "10"}));
  const nlohmann::json first = capture("first");
  ASSERT_FALSE(first.is_null());
  const long mapped_first = std::stol(first["status"]["sweeps_mapped"].get<std::string>());

  master_->signal(SIGINT);
  master_->wait(kLong_s);  // its exit status does not matter: the node must see it gone
  ASSERT_FALSE(test::tcp_port_open(port_)) << master_->log();
  ASSERT_TRUE(node_->wait_for_log("(the master at \\S+ went away)", kLong_s)) << node_->log();
  ASSERT_EQ(node_->wait(0.0), -1) << "the node ended: " << node_->log();
  ASSERT_NO_FATAL_FAILURE(start_master());
  ASSERT_TRUE(node_->wait_for_log(
      "(answers again \\(pid [0-9]+\\): subscriptions, topics and services registered again)", kLong_s))
      << node_->log();

  // Topics arrive again (the probe subscribes through the new master), and the drive's rest maps.
  const double t_back = test::wall_now_s();
  ASSERT_NO_FATAL_FAILURE(play_bag("2", {"-s", "10"}));
  const nlohmann::json again = capture("again", t_back);
  ASSERT_FALSE(again.is_null());
  const nlohmann::json& st = again["status"];
  EXPECT_EQ(st["master_lost"], "1");
  EXPECT_EQ(st["master_registrations"], "1");
  EXPECT_GT(std::stol(st["sweeps_mapped"].get<std::string>()) - mapped_first, 400);
  EXPECT_EQ(st["frames_dropped"], "0");
  EXPECT_EQ(count_in_log("went away"), 1) << node_->log();
  EXPECT_GT(again["grid_occupied"].size(), first["grid_occupied"].size());
  // The services answer through the new master.
  ASSERT_EQ(run({"/usr/bin/rosservice", "call", "/octo_server/reset"}, dir_ + "/reset.log"), 0)
      << read_text(dir_ + "/reset.log");
  EXPECT_TRUE(node_->wait_for_log("(~reset: the map is empty)", kLong_s)) << node_->log();
}

}  // namespace
}  // namespace omni
