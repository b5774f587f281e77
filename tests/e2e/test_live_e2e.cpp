// The live server as the user runs it: radar_emulator streams the default scene over loopback at
// 4x real time into `octo_server --source tcp: --http`, /status and /map.bt are polled while it
// maps, then SIGTERM: the saved map equals the offline map of the same scene, leaf by leaf.
// Also: --resume continues a saved map, and bad live options are exit-2 errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "octo_server/config/loader.hpp"
#include "octo_server/export/map_resume.hpp"
#include "octo_server/run/offline_run.hpp"
#include "octo_server/run/source_factory.hpp"
#include "radar_io/link/socket.hpp"
#include "support/octree_compare.hpp"
#include "support/process_helper.hpp"

// Last: httplib.h pulls in <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace omni {
namespace {

namespace fs = std::filesystem;
const std::string kRoot = OMNI_SOURCE_DIR;
const std::string kBin = std::string(OMNI_BINARY_DIR) + "/octo_server/apps/";
const std::string kConfig = kRoot + "/config/default.yaml";

class LiveE2e : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("omni_live_e2e_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string log(const char* name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

RadarMap offline_map(const std::vector<std::string>& overrides = {}) {
  const AppConfig config = load_config(kConfig, overrides);
  auto source = open_source(config.source_uri, config);
  RadarMap map(config.map);
  run_offline(config, *source, map, RunControls{});
  return map;
}

TEST_F(LiveE2e, EmulatedRadarAtFourTimesRealTimeMapsLikeOffline) {
  test::ChildProcess emulator({kBin + "radar_emulator", "--config", kConfig, "--listen", "127.0.0.1:0", "--speed", "4"},
                              log("emulator.log"));
  const auto radar_port = emulator.wait_for_log(R"(listening on 127\.0\.0\.1:(\d+))", 60);
  ASSERT_TRUE(radar_port) << emulator.log();
  const std::string prefix = (dir_ / "live").string();
  test::ChildProcess server({kBin + "octo_server", "--config", kConfig, "--source", "tcp:127.0.0.1:" + *radar_port,
                             "--http", "127.0.0.1:0", "--out", prefix, "--set", "live.autosave_s=1",
                             // A queue longer than the stream: however loaded the machine, no frame
                             // can be dropped, so the map must equal the offline one.
                             "--set", "live.queue_frames=100000"},
                            log("server.log"));
  const auto http_port = server.wait_for_log(R"(listening on http://127\.0\.0\.1:(\d+))", 60);
  ASSERT_TRUE(http_port) << server.log();

  httplib::Client client("127.0.0.1", std::stoi(*http_port));
  client.set_read_timeout(30, 0);
  nlohmann::json status;
  int polls = 0, maps_read = 0, polls_while_mapping = 0;
  for (int i = 0; i < 3000; ++i) {  // bounded: 3000 polls of ~0.1 s at most
    auto res = client.Get("/status");
    ASSERT_TRUE(res && res->status == 200);
    status = nlohmann::json::parse(res->body);
    ++polls;
    auto bt = client.Get("/map.bt");
    ASSERT_TRUE(bt && bt->status == 200);
    octomap::OcTree tree(0.1);
    std::istringstream in(bt->body);
    ASSERT_TRUE(tree.readBinary(in));
    ++maps_read;
    if (status["source"]["state"] == "running" && status["frames"]["processed"].get<long>() > 0) ++polls_while_mapping;
    if (status["source"]["state"] != "running" && status["source"]["mapping_done"]) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(status["source"]["state"], "ended") << status.dump(2);
  EXPECT_GT(polls_while_mapping, 0);  // served while it mapped (how often depends on the machine's load)
  EXPECT_EQ(emulator.wait(30), 0) << emulator.log();

  server.signal(SIGTERM);
  ASSERT_EQ(server.wait(120), 0) << server.log();
  EXPECT_EQ(status["frames"]["dropped"], 0);
  EXPECT_EQ(status["link"]["rejected"], 0);
  EXPECT_EQ(status["link"]["sweeps_without_pose"], 0);
  EXPECT_EQ(status["frames"]["processed"], status["frames"]["received"]);
  EXPECT_GT(status["latency_ms"]["total"].get<long>(), 1000);
  EXPECT_GE(status["saves"]["autosaves"].get<long>(), 1);

  const RadarMap offline = offline_map();
  const AppConfig config = load_config(kConfig, {});
  const std::unique_ptr<RadarMap> saved = load_map_ot(prefix + ".ot", config.map);
  EXPECT_EQ(test::octree_difference(offline.tree(), saved->tree()), "");
  std::ifstream report(prefix + "_report.json");
  const nlohmann::json r = nlohmann::json::parse(report);
  EXPECT_EQ(r["live"]["received"], status["frames"]["received"]);
}

TEST_F(LiveE2e, ResumeContinuesASavedMap) {
  const std::string first = (dir_ / "first").string(), second = (dir_ / "second").string();
  test::ChildProcess a({kBin + "octo_server", "--config", kConfig, "--out", first}, log("a.log"));
  ASSERT_EQ(a.wait(300), 0) << a.log();
  test::ChildProcess b(
      {kBin + "octo_server", "--config", kConfig, "--out", second, "--resume", first + ".ot", "--set", "sim.seed=2"},
      log("b.log"));
  ASSERT_EQ(b.wait(300), 0) << b.log();
  // The same as mapping the second run on top of the first in one process.
  const AppConfig config = load_config(kConfig, {"sim.seed=2"});
  RadarMap expected = offline_map();
  auto source = open_source(config.source_uri, config);
  run_offline(config, *source, expected, RunControls{});
  const std::unique_ptr<RadarMap> got = load_map_ot(second + ".ot", config.map);
  EXPECT_EQ(test::octree_difference(expected.tree(), got->tree()), "");
}

TEST_F(LiveE2e, BadLiveOptionsAreUsageErrors) {
  auto run = [&](std::vector<std::string> extra, const char* name) {
    std::vector<std::string> argv = {kBin + "octo_server", "--config", kConfig, "--out", (dir_ / "x").string()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    test::ChildProcess p(argv, log(name));
    const int rc = p.wait(120);
    return std::make_pair(rc, p.log());
  };
  auto [rc1, log1] = run({"--resume", (dir_ / "missing.ot").string()}, "r1.log");
  EXPECT_EQ(rc1, 2);
  EXPECT_NE(log1.find("no such file"), std::string::npos) << log1;
  auto [rc2, log2] = run({"--http", "127.0.0.1:99999"}, "r2.log");
  EXPECT_EQ(rc2, 2);
  EXPECT_NE(log2.find("port in 0..65535"), std::string::npos) << log2;
  auto [rc3, log3] = run({"--source", "tcp:localhost"}, "r3.log");
  EXPECT_EQ(rc3, 2);
  auto [rc4, log4] = run({"--set", "live.queue_frames=0"}, "r4.log");
  EXPECT_EQ(rc4, 2);
  EXPECT_NE(log4.find("live.queue_frames"), std::string::npos) << log4;
}

// Without --http, a tcp: source whose radar is not there blocks while it reconnects: SIGTERM
// still ends the run promptly, with the maps written (nothing mapped yet, but nothing lost).
TEST_F(LiveE2e, SigtermEndsAnOfflineRunOnADeadLink) {
  std::uint16_t port = 0;
  {
    net::Socket probe = net::listen_tcp(net::parse_endpoint("127.0.0.1:0"));
    port = net::local_port(probe);
  }  // closed again: nothing listens there
  const std::string prefix = (dir_ / "dead").string();
  test::ChildProcess server(
      {kBin + "octo_server", "--config", kConfig, "--source", "tcp:127.0.0.1:" + std::to_string(port), "--out", prefix},
      log("dead.log"));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  server.signal(SIGTERM);
  // Promptly: a generous bound for a loaded machine (the reconnect backoff is at most 2 s).
  ASSERT_EQ(server.wait(120), 0) << server.log();
  EXPECT_TRUE(fs::exists(prefix + ".bt")) << server.log();
  EXPECT_TRUE(fs::exists(prefix + ".ot"));
  std::ifstream report(prefix + "_report.json");
  const nlohmann::json r = nlohmann::json::parse(report);
  EXPECT_EQ(r["interrupted"], true);
}

// radar_emulator needs no configuration file: on octo_server's built-in defaults it streams a
// scene, and octo_server maps that stream.
TEST_F(LiveE2e, EmulatorRunsWithoutAConfigFile) {
  test::ChildProcess emulator({kBin + "radar_emulator", "--source", "sim:" + kRoot + "/config/scenes/side_cans.yaml",
                               "--listen", "127.0.0.1:0", "--speed", "0"},
                              log("noconfig_emulator.log"));
  const auto radar_port = emulator.wait_for_log(R"(listening on 127\.0\.0\.1:(\d+))", 60);
  ASSERT_TRUE(radar_port) << emulator.log();
  const std::string prefix = (dir_ / "noconfig").string();
  test::ChildProcess server(
      {kBin + "octo_server", "--config", kConfig, "--source", "tcp:127.0.0.1:" + *radar_port, "--out", prefix},
      log("noconfig_server.log"));
  EXPECT_EQ(emulator.wait(120), 0) << emulator.log();  // the stream ends with the scene
  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(120), 0) << server.log();
  std::ifstream report(prefix + "_report.json");
  ASSERT_TRUE(report) << server.log();
  const nlohmann::json r = nlohmann::json::parse(report);
  EXPECT_GT(r["counts"]["mapped"].get<long>(), 0) << r.dump();
}

// Bound beyond loopback without http.token: a token is generated, printed once (to stderr, not
// through the log), and the routes that change the map or write files need it.
TEST_F(LiveE2e, BeyondLoopbackAGeneratedTokenIsPrintedOnceAndRequired) {
  const std::string prefix = (dir_ / "open").string();
  test::ChildProcess server({kBin + "octo_server", "--config", kConfig, "--http", "0.0.0.0:0", "--out", prefix},
                            log("open.log"));
  const auto port = server.wait_for_log(R"(listening on http://0\.0\.0\.0:(\d+))", 60);
  ASSERT_TRUE(port) << server.log();
  const auto token = server.wait_for_log(R"(need this token.*: ([0-9a-f]{64}))", 60);
  ASSERT_TRUE(token) << server.log();
  httplib::Client client("127.0.0.1", std::stoi(*port));
  client.set_read_timeout(60, 0);
  auto refused = client.Post("/save", "", "application/json");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 401) << refused->body;
  auto wrong = client.Post("/save", {{"Authorization", "Bearer " + std::string(64, '0')}}, "", "application/json");
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 401) << wrong->body;
  auto saved = client.Post("/save", {{"Authorization", "Bearer " + *token}}, "", "application/json");
  ASSERT_TRUE(saved);
  EXPECT_EQ(saved->status, 200) << saved->body;
  auto status = client.Get("/status");
  ASSERT_TRUE(status);
  EXPECT_EQ(status->status, 200);
  EXPECT_EQ(status->body.find(*token), std::string::npos);
  server.signal(SIGTERM);
  ASSERT_EQ(server.wait(120), 0) << server.log();
  const std::string text = server.log();
  const std::size_t first = text.find(*token);
  EXPECT_NE(first, std::string::npos);
  EXPECT_EQ(text.find(*token, first + 1), std::string::npos) << "the token was printed more than once";
}

// A live run that fails at run time (here: its HTTP port is taken) exits 1, as an offline run
// does; exit 2 stays for bad usage and configuration.
TEST_F(LiveE2e, ARunTimeFailureExitsOne) {
  net::Socket taken = net::listen_tcp(net::parse_endpoint("127.0.0.1:0"));
  const std::string port = std::to_string(net::local_port(taken));
  std::vector<std::string> argv = {
      kBin + "octo_server", "--config", kConfig, "--out", (dir_ / "busy").string(), "--http", "127.0.0.1:" + port};
  test::ChildProcess p(argv, log("busy.log"));
  const int rc = p.wait(120);
  EXPECT_EQ(rc, 1) << p.log();
  EXPECT_NE(p.log().find("cannot bind"), std::string::npos) << p.log();
}

}  // namespace
}  // namespace omni
