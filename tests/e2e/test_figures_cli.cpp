// octo_server --figures and radar_plot as commands: the figures written, redrawn, selected, and
// exit 2 without gnuplot or with bad arguments.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "octo_server/figures/plots.hpp"

namespace omni {
namespace {

namespace fs = std::filesystem;
const std::string kRoot = OMNI_SOURCE_DIR;
const std::string kServer = std::string(OMNI_BINARY_DIR) + "/octo_server/apps/octo_server";
const std::string kPlot = std::string(OMNI_BINARY_DIR) + "/octo_server/apps/radar_plot";

class FigureFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("omni_figcli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

int run(const std::string& cmd) {
  const int status = std::system((cmd + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST_F(FigureFiles, ServerFiguresFlagAndRadarPlot) {
  std::ofstream(dir_ / "scene.yaml")
      << "objects:\n  - {type: cylinder, x: 0.6, y: 0.7, radius_m: 0.033, z_max_m: 0.6}\n"
      << "trajectory:\n  segments:\n    - {type: straight, length_m: 1.2, speed_mps: 0.2}\n";
  const std::string prefix = (dir_ / "cli").string();
  const std::string args = " --config " + kRoot +
                           "/config/default.yaml --source sim:" + (dir_ / "scene.yaml").string() + " --out " + prefix +
                           " --figures";
  // Without gnuplot on PATH: exit 2 before mapping, nothing written.
  EXPECT_EQ(run("env PATH=" + (dir_ / "nobin").string() + " " + kServer + args), 2);
  EXPECT_FALSE(fs::exists(prefix + ".bt"));
  ASSERT_EQ(run(kServer + args), 0);
  EXPECT_TRUE(fs::exists(figure_data_path(prefix)));
  for (FigureKind kind : kAllFigures) {
    EXPECT_TRUE(fs::exists(figure_path(prefix, kind))) << figure_name(kind);
    fs::remove(figure_path(prefix, kind));
  }
  ASSERT_EQ(run(kPlot + " " + prefix), 0);
  for (FigureKind kind : kAllFigures) EXPECT_TRUE(fs::exists(figure_path(prefix, kind))) << figure_name(kind);
  ASSERT_EQ(run(kPlot + " " + prefix + " --out " + (dir_ / "again").string() + " --only map,energy"), 0);
  EXPECT_TRUE(fs::exists(figure_path((dir_ / "again").string(), FigureKind::Map)));
  EXPECT_FALSE(fs::exists(figure_path((dir_ / "again").string(), FigureKind::Doa)));
  EXPECT_EQ(run(kPlot + " " + prefix + " --only colours"), 2);
  EXPECT_EQ(run(kPlot + " " + (dir_ / "no_such_run").string()), 2);
  EXPECT_EQ(run("env PATH=" + (dir_ / "nobin").string() + " " + kPlot + " " + prefix), 2);
}

}  // namespace
}  // namespace omni
