#include "support/bag_test_support.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "radar_io/bag/records.hpp"

namespace omni::test {

namespace fs = std::filesystem;

nlohmann::json default_bag_spec() {
  return {
      {"start_time_s", 1000.0},
      {"duration_s", 8.0},
      {"latency_s", 0.001},
      {"compression", "lz4"},
      {"chunk_threshold", 256 * 1024},
      {"topics", {{"radar", "/omniradar_node/radar_raw"}, {"odom", "/odom"}, {"tf", "/tf"}, {"map", "/map"}}},
      {"frames", {{"map", "map"}, {"odom", "odom"}, {"base", "base_footprint"}}},
      {"trajectory", {{"x", 0.0}, {"y", 0.0}, {"yaw_deg", 0.0}, {"speed_mps", 0.25}}},
      {"mount", {{"x", 0.0}, {"y", 0.15}, {"z", 0.2}, {"yaw_deg", 90.0}}},
      {"map_odom",
       {{"x", 0.4},
        {"y", -0.3},
        {"yaw_deg", 8.0},
        {"dx_per_s", 0.005},
        {"dy_per_s", -0.002},
        {"dyaw_deg_per_s", 0.1},
        {"period_s", 0.2}}},
      {"odometry", {{"period_s", 0.02}, {"repeat_every", 5}, {"repeat_dt_s", 0.0005}}},
      {"radar",
       {{"sample_rate_hz", 25.0e6},
        {"bandwidth_hz", 7.0e9},
        {"carrier_hz", 60.0e9},
        {"rx_spacing_m", 1.16e-3},
        {"t_sweep_s", 0.0005},
        {"n_sweeps", 2},
        {"period_s", 0.08},
        {"offset_s", 0.013},
        {"pad_words", 16},
        {"max_range_m", 4.0},
        {"beam_azimuth_3db_deg", 50.0},
        {"noise_v", 0.1},
        {"seed", 1},
        {"ric_config", "06-FE-00-69-60-7A-C0-00-00-00-00-2C-00-00-00-00-01-DC-64"}}},
      {"targets", nlohmann::json::array({{{"x", 0.7}, {"y", 0.9}, {"amplitude_v", 0.15}},
                                         {{"x", 1.4}, {"y", 1.15}, {"amplitude_v", 0.15}}})},
  };
}

PythonBag python_bag(nlohmann::json spec) {
  const std::pair<const char*, BagTopicKind> kinds[] = {{"radar", BagTopicKind::Radar},
                                                        {"odometry", BagTopicKind::Odometry},
                                                        {"tf", BagTopicKind::Tf},
                                                        {"map", BagTopicKind::Map}};
  for (const auto& [name, kind] : kinds) {
    const RosMessageType& t = ros_message_type(kind);
    spec["types"][name] = {{"datatype", t.datatype}, {"md5sum", t.md5sum}, {"definition", t.definition}};
  }
  const std::string script = OMNI_SOURCE_DIR "/tests/support/make_test_bag.py";
  std::stringstream script_text;
  script_text << std::ifstream(script).rdbuf();
  char key[32];
  std::snprintf(key, sizeof key, "%016zx", std::hash<std::string>{}(spec.dump() + script_text.str()));
  const fs::path dir = fs::path(OMNI_BINARY_DIR) / "test_data" / "python_bags";
  fs::create_directories(dir);
  PythonBag bag{(dir / (std::string(key) + ".bag")).string(), nullptr};
  const std::string summary = bag.path + ".summary.json";
  if (!fs::exists(bag.path)) {  // generate under private names, then rename: the bag last
    const std::string tmp = bag.path + ".tmp" + std::to_string(::getpid());
    spec["out"] = tmp;
    std::ofstream(tmp + ".spec.json") << spec.dump(2);
    const std::string command = "/usr/bin/python3 " + script + " '" + tmp + ".spec.json' > '" + tmp + ".summary.json'";
    if (std::system(command.c_str()) != 0) {
      ADD_FAILURE() << "make_test_bag.py failed: " << command;
      return bag;
    }
    fs::rename(tmp + ".summary.json", summary);
    fs::rename(tmp, bag.path);
    fs::remove(tmp + ".spec.json");
  }
  std::ifstream in(summary);
  bag.summary = nlohmann::json::parse(in);
  return bag;
}

std::string test_folder() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "suite";
  const fs::path dir = fs::path(OMNI_BINARY_DIR) / "test_data" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

}  // namespace omni::test
