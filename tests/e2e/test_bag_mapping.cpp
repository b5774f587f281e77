// Bags mapped end to end: a python3-rosbag bag of a simulated scene (odometry repeats, a map ->
// odom offset, padded echoes, faults) maps its targets where the truth says; recording a run and
// mapping the recording gives the identical map; damaged bags and bad topics fail as promised.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "octo_server/config/loader.hpp"
#include "octo_server/run/offline_run.hpp"
#include "octo_server/run/source_factory.hpp"
#include "radar_io/bag/source.hpp"
#include "radar_io/bag/writer.hpp"
#include "sim/source.hpp"
#include "support/bag_test_support.hpp"

namespace omni {
namespace {

namespace fs = std::filesystem;

const std::string kKobuki = std::string(OMNI_SOURCE_DIR) + "/config/ric60a_kobuki.yaml";
const std::string kServer = std::string(OMNI_BINARY_DIR) + "/octo_server/apps/octo_server";

struct Mapped {
  RunResult result;
  std::unique_ptr<RadarMap> map;
  std::map<std::string, double> counts;
};

Mapped map_bag(const std::string& bag, std::vector<std::string> overrides = {}, RecordSink* record = nullptr) {
  overrides.push_back("source.uri=bag:" + bag);
  const AppConfig config = load_config(kKobuki, overrides);
  auto source = open_source(config.source_uri, config);
  if (record) {
    EXPECT_TRUE(source->attach_recorder(record));
  }
  Mapped m;
  m.map = std::make_unique<RadarMap>(config.map);
  RunControls controls;
  controls.config_file = kKobuki;
  m.result = run_offline(config, *source, *m.map, controls);
  for (const auto& [name, value] : source->counters()) m.counts[name] = value;
  return m;
}

// Occupied slice cells within `radius_m` of (x, y), and their centroid.
struct Near {
  int cells = 0;
  Vec2 centroid = Vec2::Zero();
};
Near occupied_near(const SliceGrid& g, double x, double y, double radius_m) {
  Near n;
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) {
      const Vec2 c = g.center(ix, iy);
      if (g.at(ix, iy) != SliceGrid::kOccupied || (c - Vec2(x, y)).norm() > radius_m) continue;
      ++n.cells;
      n.centroid += c;
    }
  if (n.cells > 0) n.centroid /= n.cells;
  return n;
}

int run_server(const std::string& args, std::string* output = nullptr) {
  const std::string log = fs::temp_directory_path() / ("omni_bag_cli_" + std::to_string(::getpid()) + ".log");
  const int status = std::system((kServer + " " + args + " >'" + log + "' 2>&1").c_str());
  if (output) {
    std::ifstream in(log);
    *output = std::string(std::istreambuf_iterator<char>(in), {});
  }
  fs::remove(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// One python3-rosbag bag of the default world with every fault and a lidar map, shared.
class PythonScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    spec_ = test::default_bag_spec();
    spec_["faults"] = {{"odometry_nan_at_s", {2.0}},
                       {"odometry_backwards_at_s", {3.0}},
                       {"tf_without_map_odom_at_s", {1.0, 4.0}},
                       {"short_echo_index", {7}},
                       {"undecodable_radar_at_s", {2.5}}};
    spec_["map_odom"]["leading_slash"] = true;  // tf1-era "/map": read as "map"
    spec_["lidar_map"] = {{"resolution_m", 0.05},  {"width", 60},          {"height", 40},
                          {"origin_x_m", -0.5},    {"origin_y_m", -0.5},   {"target_radius_m", 0.06},
                          {"known_y_min_m", -0.3}, {"known_y_max_m", 1.45}};
    const test::PythonBag bag = test::python_bag(spec_);
    bag_ = bag.path;
    summary_ = bag.summary;
  }
  static std::string bag_;
  static nlohmann::json spec_, summary_;
};
std::string PythonScene::bag_;
nlohmann::json PythonScene::spec_, PythonScene::summary_;

TEST_F(PythonScene, MapsTheTargetsWhereTheTruthSays) {
  ASSERT_FALSE(summary_.is_null());
  const Mapped m = map_bag(bag_);
  const SliceGrid& slice = m.result.slice;
  for (const auto& target : spec_["targets"]) {
    const double x = target["x"], y = target["y"];
    const Near near = occupied_near(slice, x, y, 0.15);
    ASSERT_GT(near.cells, 0) << "target at " << x << ", " << y;
    EXPECT_LT((near.centroid - Vec2(x, y)).norm(), 0.04) << "target at " << x << ", " << y;
  }
  // Every fault counted, none fatal.
  EXPECT_EQ(m.counts.at("odometry_repeats"), summary_["odometry_repeats"].get<double>());
  EXPECT_EQ(m.counts.at("odometry_invalid"), 1);
  EXPECT_EQ(m.counts.at("odometry_not_increasing"), 1);
  EXPECT_EQ(m.counts.at("tf_without_map_odom"), 2);
  EXPECT_EQ(m.counts.at("radar_rejected"), 1);
  EXPECT_EQ(m.counts.at("radar_rejected_too_few_words"), 1);
  EXPECT_EQ(m.counts.at("messages_undecodable"), 1);
  EXPECT_EQ(m.counts.at("map_odom_accepted"), summary_["tf"].get<double>());
  EXPECT_EQ(m.counts.at("stopped_early"), 0);
  const double sweeps = 2.0 * (summary_["radar"].get<double>() - 1);
  EXPECT_EQ(m.counts.at("sweeps"), sweeps);
  EXPECT_EQ(m.counts.at("sweeps_mapped") + m.counts.at("sweeps_after_last_pose"), sweeps);
  EXPECT_LE(m.counts.at("sweeps_after_last_pose"), 2);  // the last message's sweeps past 8 s
  // The radar (on its 0.15 m lever arm, no turn) travelled the 0.25 m/s drive.
  EXPECT_NEAR(m.counts.at("radar_mileage_m"), 0.25 * 7.92, 0.03);
  const auto& warnings = m.result.report["warnings"];
  EXPECT_GE(warnings.size(), 5u) << warnings.dump(2);
  // The lidar map: the radar's occupied cells mostly fall on the lidar's occupied discs.
  ASSERT_TRUE(m.result.lidar);
  const LidarComparison& l = *m.result.lidar;
  EXPECT_EQ(l.radar_occupied, l.on_lidar_occupied + l.on_lidar_free + l.on_lidar_unknown);
  EXPECT_GT(l.on_lidar_occupied, 0);
  EXPECT_GT(l.on_lidar_occupied, l.on_lidar_free);
  EXPECT_EQ(m.result.report["lidar"]["radar_occupied_cells"], l.radar_occupied);
}

// Without the map -> odom correction the same bag maps the targets 0.5 m off: the correction is
// what puts them where the truth says. They are mapped (a run that maps nothing would pass the
// first check alone), at the truth seen through the inverse correction: p_odom = T_map_odom^-1 p_map
// with T_map_odom at the time the radar (driving along x at 0.25 m/s) passes the target.
TEST_F(PythonScene, WithoutTheCorrectionTheTargetsAreOff) {
  const Mapped m = map_bag(bag_, {"bag.tf_topic=/not_there"});
  const auto& mo = spec_["map_odom"];
  ASSERT_GT(m.counts.at("sweeps_mapped"), 0);
  for (const auto& target : spec_["targets"]) {
    const double x = target["x"], y = target["y"];
    EXPECT_EQ(occupied_near(m.result.slice, x, y, 0.1).cells, 0) << "target at " << x << ", " << y;
    const double t = std::clamp(x / 0.25, 0.0, 7.92);
    const double ox = mo["x"].get<double>() + mo["dx_per_s"].get<double>() * t;
    const double oy = mo["y"].get<double>() + mo["dy_per_s"].get<double>() * t;
    const double yaw = (mo["yaw_deg"].get<double>() + mo["dyaw_deg_per_s"].get<double>() * t) * M_PI / 180.0;
    const Vec2 d(x - ox, y - oy);
    const Vec2 expected(std::cos(yaw) * d.x() + std::sin(yaw) * d.y(), -std::sin(yaw) * d.x() + std::cos(yaw) * d.y());
    const Near near = occupied_near(m.result.slice, expected.x(), expected.y(), 0.15);
    ASSERT_GT(near.cells, 0) << "target at " << x << ", " << y << " expected at " << expected.transpose();
    EXPECT_LT((near.centroid - expected).norm(), 0.06) << "target at " << x << ", " << y;
  }
}

bool same_tree(const octomap::OcTree& a, const octomap::OcTree& b) {
  std::map<octomap::OcTreeKey, float, bool (*)(const octomap::OcTreeKey&, const octomap::OcTreeKey&)> leaves(
      [](const octomap::OcTreeKey& x, const octomap::OcTreeKey& y) {
        return std::tie(x[0], x[1], x[2]) < std::tie(y[0], y[1], y[2]);
      });
  std::size_t n = 0;
  for (auto it = a.begin_leafs(), end = a.end_leafs(); it != end; ++it) leaves[it.getKey()] = it->getLogOdds(), ++n;
  std::size_t m = 0;
  for (auto it = b.begin_leafs(), end = b.end_leafs(); it != end; ++it, ++m) {
    const auto found = leaves.find(it.getKey());
    if (found == leaves.end() || found->second != it->getLogOdds()) return false;
  }
  return n == m && n > 0;
}

// Record while mapping (what octo_server --record does), then map the recording: same map.
TEST_F(PythonScene, RecordedRunMapsToTheIdenticalMap) {
  const std::string recorded = test::test_folder() + "/recorded.bag";
  Mapped first;
  {
    BagWriter writer(recorded, BagOptions{});
    first = map_bag(bag_, {}, &writer);
    writer.close();
  }
  const Mapped second = map_bag(recorded);
  EXPECT_TRUE(same_tree(first.map->tree(), second.map->tree()));
  EXPECT_EQ(first.result.slice.cells, second.result.slice.cells);
  EXPECT_EQ(second.counts.at("sweeps_mapped"), first.counts.at("sweeps_mapped"));
  // The recording holds every radar message (the rejected one too) and only clean odometry.
  EXPECT_EQ(second.counts.at("radar_messages"), first.counts.at("radar_messages"));
  EXPECT_EQ(second.counts.at("odometry_repeats"), 0);
  EXPECT_EQ(second.counts.at("odometry_invalid"), 0);
  // The lidar /map travels into the recording: the comparison is the same.
  ASSERT_TRUE(first.result.lidar);
  ASSERT_TRUE(second.result.lidar);
  EXPECT_EQ(second.result.lidar->lidar.cells, first.result.lidar->lidar.cells);
  EXPECT_EQ(second.result.lidar->on_lidar_occupied, first.result.lidar->on_lidar_occupied);
}

// The raw-level simulator recorded while it is mapped (octo_server --record with
// sim.level=raw), then the recording mapped: the identical map. 1 ms sweeps every 20 ms keep
// the bag small (13 MB).
TEST(BagMapping, RecordedRawSimulationMapsToTheIdenticalMap) {
  const std::string root = OMNI_SOURCE_DIR;
  const AppConfig config =
      load_config(root + "/config/default.yaml", {"sim.level=raw", "radar.t_sweep_s=0.001", "sim.sweep_period_s=0.02"});
  const std::string recorded = test::test_folder() + "/sim_raw.bag";
  RadarMap simulated(config.map);
  RunControls controls;
  {
    SimSource sim(load_scene(config.source_uri.substr(4)), config.radar, config.mount, config.sim, config.range_fft);
    BagWriter writer(recorded, config.bag);
    ASSERT_TRUE(sim.attach_recorder(&writer));
    run_offline(config, sim, simulated, controls);
    writer.close();
    EXPECT_EQ(writer.messages(), 2L * sim.sweep_count() + 1);  // an echo and an odometry per sweep, one /tf
  }
  BagSource bag(recorded, config.bag, config.radar, config.range_fft, config.mount);
  RadarMap replayed(config.map);
  const RunResult r = run_offline(config, bag, replayed, controls);
  EXPECT_GT(r.report["counts"]["mapped"].get<long>(), 100);
  EXPECT_TRUE(same_tree(simulated.tree(), replayed.tree()));
}

TEST_F(PythonScene, CutShortBagMapsWhatIsReadableAndExitsZero) {
  const std::string dir = test::test_folder();
  const std::string cut = dir + "/cut.bag";
  {
    std::ifstream in(bag_, std::ios::binary);
    std::vector<char> data(fs::file_size(bag_) * 7 / 10);
    in.read(data.data(), static_cast<std::streamsize>(data.size()));
    std::ofstream(cut, std::ios::binary).write(data.data(), static_cast<std::streamsize>(data.size()));
  }
  const std::string prefix = dir + "/cut_run";
  std::string log;
  ASSERT_EQ(run_server("--config " + kKobuki + " --source bag:" + cut + " --out " + prefix, &log), 0) << log;
  std::ifstream in(prefix + "_report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report["source_counts"]["stopped_early"], 1);
  EXPECT_EQ(report["source_counts"]["indexed"], 0);
  EXPECT_GT(report["source_counts"]["sweeps_mapped"].get<double>(), 100);
  const std::string warnings = report["warnings"].dump();
  EXPECT_NE(warnings.find("reading stopped early at byte"), std::string::npos) << warnings;
  EXPECT_NE(log.find("reading stopped early"), std::string::npos) << log;  // also on the console
  EXPECT_GT(report["counts"]["mapped"].get<long>(), 0);
}

TEST_F(PythonScene, CliWritesTheLidarComparisonFiles) {
  const std::string prefix = test::test_folder() + "/cli_run";
  std::string log;
  ASSERT_EQ(run_server("--config " + kKobuki + " --source bag:" + bag_ + " --out " + prefix, &log), 0) << log;
  for (const char* suffix : {"_lidar.pgm", "_lidar.yaml", "_overlay.png", "_slice.pgm", "_report.json"})
    EXPECT_TRUE(fs::exists(prefix + suffix)) << suffix;
  std::ifstream png(prefix + "_overlay.png", std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

TEST_F(PythonScene, CliRecordsTheRunAsABag) {
  const std::string dir = test::test_folder();
  std::string log;
  ASSERT_EQ(run_server("--config " + kKobuki + " --source bag:" + bag_ + " --out " + dir + "/run --record " + dir +
                           "/again.bag",
                       &log),
            0)
      << log;
  EXPECT_TRUE(fs::exists(dir + "/again.bag"));
  EXPECT_FALSE(fs::exists(dir + "/again.bag.active"));
  EXPECT_NE(log.find("recorded " + dir + "/again.bag"), std::string::npos) << log;
  BagReader reader(dir + "/again.bag", BagOptions{});
  long radar = 0;
  for (BagMessage m; reader.next(m);) radar += m.kind == BagTopicKind::Radar;
  EXPECT_EQ(radar, summary_["radar"].get<long>());
}

TEST_F(PythonScene, MissingTopicsExitTwoNamingTheTopicAndListingTheBags) {
  std::string log;
  EXPECT_EQ(run_server("--config " + kKobuki + " --source bag:" + bag_ + " --set bag.odom_topic=/odometry", &log), 2);
  EXPECT_NE(log.find("has no topic /odometry (configuration key bag.odom_topic)"), std::string::npos) << log;
  EXPECT_NE(log.find("/odom (nav_msgs/Odometry"), std::string::npos) << log;
  EXPECT_EQ(run_server("--config " + kKobuki + " --source bag:" + bag_ + " --set bag.radar_topic=/radar", &log), 2);
  EXPECT_NE(log.find("has no topic /radar (configuration key bag.radar_topic)"), std::string::npos) << log;
  EXPECT_NE(log.find("/omniradar_node/radar_raw (omniradar/RadarEcho"), std::string::npos) << log;
}

// A RadarEcho of another definition (here one without ric_config) has another MD5: the radar
// topic is unusable, the message says which MD5 was found and which is expected.
TEST(BagMapping, WrongRadarMd5IsNamed) {
  nlohmann::json spec = test::default_bag_spec();
  spec["duration_s"] = 0.5;
  std::string definition = ros_message_type(BagTopicKind::Radar).definition;
  definition.erase(definition.find("string ric_config\n"), std::string("string ric_config\n").size());
  spec["radar_variant"] = {{"datatype", "omniradar/RadarEcho"}, {"definition", definition}};
  const test::PythonBag python = test::python_bag(spec);
  ASSERT_FALSE(python.summary.is_null());
  const std::string& bag = python.path;
  BagReader reader(bag, BagOptions{});
  BagMessage m;
  while (reader.next(m)) EXPECT_NE(m.kind, BagTopicKind::Radar);
  EXPECT_GT(reader.status().wrong_type, 0);  // counted and skipped, never decoded
  std::string log;
  EXPECT_EQ(run_server("--config " + kKobuki + " --source bag:" + bag, &log), 2);
  EXPECT_NE(log.find("not omniradar/RadarEcho [f452cab5a434d664e23178fbbb3e03ad]"), std::string::npos) << log;
}

TEST(BagConfig, KeysComeFromTheKobukiConfigAndOverrides) {
  const AppConfig c = load_config(kKobuki, {"bag.radar_topic=/radar/raw", "bag.odom_duplicate_window_s=0.01"});
  EXPECT_EQ(c.bag.radar_topic, "/radar/raw");
  EXPECT_EQ(c.bag.odom_topic, "/odom");
  EXPECT_EQ(c.bag.tf_topic, "/tf");
  EXPECT_EQ(c.bag.map_topic, "/map");
  EXPECT_EQ(c.bag.map_frame, "map");
  EXPECT_EQ(c.bag.odom_frame, "odom");
  EXPECT_DOUBLE_EQ(c.bag.odom_duplicate_window_s, 0.01);
  EXPECT_THROW(load_config(kKobuki, {"bag.odom_topic="}), ConfigError);  // names must not be empty
  EXPECT_THROW(load_config(kKobuki, {"bag.odom_duplicate_window_s=-1"}), ConfigError);
  EXPECT_THROW(load_config(kKobuki, {"bag.odom_topics=/odom"}), ConfigError);
}

TEST(BagMapping, RecordingAProfileLevelSimulationIsRefused) {
  std::string log;
  const std::string out = test::test_folder() + "/sim.bag";
  EXPECT_EQ(run_server("--config " + std::string(OMNI_SOURCE_DIR) + "/config/default.yaml --record " + out, &log), 2);
  EXPECT_NE(log.find("add --set sim.level=raw"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".active"));
}

// Streaming: a bag four times longer (the robot shuttling over the same cans, so the map stays
// the same size) is mapped with the same peak memory, far below the growth of the file.
TEST(BagMapping, PeakMemoryDoesNotGrowWithTheBagsLength) {
  const std::string dir = test::test_folder();
  auto shuttle = [&](int passes) {
    std::string yaml =
        "name: shuttle\nobjects:\n"
        "  - {type: cylinder, name: can_1, x: 1.0, y: 0.6, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: "
        "metal}\n"
        "  - {type: cylinder, name: can_2, x: 2.0, y: -0.6, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: "
        "metal}\n"
        "trajectory:\n  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}\n  segments:\n";
    for (int i = 0; i < passes; ++i)
      yaml +=
          "    - {type: straight, length_m: 3.0, speed_mps: 0.3}\n    - {type: turn, angle_deg: 180, rate_deg_s: 90}\n";
    const std::string scene = dir + "/shuttle_" + std::to_string(passes) + ".yaml";
    std::ofstream(scene) << yaml;
    return scene;
  };
  const std::string config = std::string(OMNI_SOURCE_DIR) + "/config/default.yaml";
  const std::string raw = " --set sim.level=raw --set radar.t_sweep_s=0.001 --set sim.sweep_period_s=0.02";
  struct Run {
    double bag_mib = 0.0, peak_rss_mib = 0.0;
  };
  auto record_and_map = [&](int passes) {
    const std::string bag = dir + "/shuttle_" + std::to_string(passes) + ".bag";
    const std::string out = dir + "/shuttle_" + std::to_string(passes);
    std::string log;
    EXPECT_EQ(run_server("--config " + config + " --source sim:" + shuttle(passes) + raw + " --out " + out +
                             "_sim --record " + bag,
                         &log),
              0)
        << log;
    EXPECT_EQ(run_server("--config " + config + " --source bag:" + bag + " --out " + out, &log), 0) << log;
    std::ifstream in(out + "_report.json");
    const nlohmann::json report = nlohmann::json::parse(in);
    return Run{static_cast<double>(fs::file_size(bag)) / (1024.0 * 1024.0),
               report["memory"]["peak_rss_mib"].get<double>()};
  };
  const Run short_run = record_and_map(2), long_run = record_and_map(8);
  RecordProperty("short_bag_mib", std::to_string(short_run.bag_mib));
  RecordProperty("long_bag_mib", std::to_string(long_run.bag_mib));
  RecordProperty("short_peak_rss_mib", std::to_string(short_run.peak_rss_mib));
  RecordProperty("long_peak_rss_mib", std::to_string(long_run.peak_rss_mib));
  ASSERT_GT(long_run.bag_mib, 3.5 * short_run.bag_mib);
  EXPECT_LT(long_run.peak_rss_mib - short_run.peak_rss_mib, 0.1 * (long_run.bag_mib - short_run.bag_mib))
      << "peak RSS " << short_run.peak_rss_mib << " -> " << long_run.peak_rss_mib << " MiB for bags of "
      << short_run.bag_mib << " -> " << long_run.bag_mib << " MiB";
}

}  // namespace
}  // namespace omni
