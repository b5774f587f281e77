// octo_server as a command on the default scene: every output file, usage errors, --help and
// --version, a bad scene named by its key.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace omni {
namespace {

namespace fs = std::filesystem;

const std::string kRoot = OMNI_SOURCE_DIR;
const std::string kServer = std::string(OMNI_BINARY_DIR) + "/octo_server/apps/octo_server";

int run_server(const std::string& args) {
  const std::string cmd = kServer + " " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class ServerCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("omni_e2e_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string cfg() const { return "--config " + kRoot + "/config/default.yaml"; }
  fs::path dir_;
};

TEST_F(ServerCli, WritesEveryOutputFile) {
  const std::string prefix = (dir_ / "run").string();
  ASSERT_EQ(run_server(cfg() + " --out " + prefix), 0);
  for (const char* suffix : {".bt", ".ot", ".pcd", "_slice.pgm", "_slice.yaml", "_report.json"})
    EXPECT_TRUE(fs::exists(prefix + suffix)) << suffix;
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
}

TEST_F(ServerCli, BadUsageExitsTwoAndWritesNothing) {
  const std::string prefix = (dir_ / "bad").string();
  EXPECT_EQ(run_server(cfg() + " --out " + prefix + " --set radar.mount.yawdeg=3"), 2);
  EXPECT_EQ(run_server(cfg() + " --out " + prefix + " --set map.resolution_m=-1"), 2);
  EXPECT_EQ(run_server(cfg() + " --out " + prefix + " --source ftp:somewhere"), 2);
  EXPECT_EQ(run_server(cfg() + " --out " + prefix + " --source sim:/nonexistent/scene.yaml"), 2);
  EXPECT_EQ(run_server("--config /nonexistent.yaml --out " + prefix), 2);
  EXPECT_EQ(run_server(cfg() + " --out /proc/forbidden/x"), 2);
  EXPECT_EQ(run_server("--no-such-flag"), 2);
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(ServerCli, HelpAndVersion) {
  EXPECT_EQ(run_server("--help"), 0);
  EXPECT_EQ(run_server("--version"), 0);
}

// What a command prints on standard output, and its exit status.
std::pair<std::string, int> output_of(const std::string& cmd) {
  std::string out;
  FILE* pipe = popen((cmd + " 2>/dev/null").c_str(), "r");
  if (pipe == nullptr) return {"", -1};
  char buf[256];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) out += buf;
  const int status = pclose(pipe);
  return {out, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

TEST(Programs, EveryProgramPrintsItsNameAndVersion) {
  const std::string bin = std::string(OMNI_BINARY_DIR);
  for (const std::string program :
       {"octo_server/apps/octo_server", "octo_server/apps/radar_emulator", "octo_server/apps/radar_plot",
        "octo_server/apps/radar_calibrate", "bench/radar_bench", "bench/radar_quality"}) {
    const auto [out, rc] = output_of(bin + "/" + program + " --version");
    EXPECT_EQ(rc, 0) << program;
    const std::string name = fs::path(program).filename().string();
    EXPECT_EQ(out.rfind(name + " " + OMNI_VERSION, 0), 0u) << program << " printed '" << out << "'";
  }
}

TEST_F(ServerCli, BadSceneNamesTheKey) {
  const fs::path scene = dir_ / "scene.yaml";
  std::ofstream(scene) << "objects:\n  - {type: cylinder, x: 1, y: 1, radius_m: -0.1, z_max_m: 1}\n"
                       << "trajectory:\n  segments:\n    - {type: straight, length_m: 1, speed_mps: 0.2}\n";
  const std::string log = (dir_ / "log.txt").string();
  const std::string cmd =
      kServer + " " + cfg() + " --out " + (dir_ / "x").string() + " --source sim:" + scene.string() + " 2>" + log;
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("radius_m"), std::string::npos) << text;
  EXPECT_NE(text.find("scene.yaml"), std::string::npos) << text;
}

}  // namespace
}  // namespace omni
