// radar_calibrate end to end: a simulated turn on the spot past a reflector gives back the
// simulator's own beam pattern as the angle-compensation table (thesis 4.7.5).
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "doppler/compensation.hpp"
#include "sim/echo_model.hpp"
#include "sim/options.hpp"

namespace omni {
namespace {

const std::string kRoot = OMNI_SOURCE_DIR;
const std::string kCalibrate = std::string(OMNI_BINARY_DIR) + "/octo_server/apps/radar_calibrate";

TEST(RadarCalibrate, SimulatedTurnRecoversTheBeamPattern) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("omni_test_calibrate_" + std::to_string(::getpid()) + ".yaml");
  std::filesystem::remove(out);
  const std::string cmd = kCalibrate + " --config " + kRoot + "/config/default.yaml --source sim:" + kRoot +
                          "/config/scenes/calibration_turn.yaml --range 0.6:1.0 --out " + out.string() +
                          " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const YAML::Node table = YAML::LoadFile(out.string())["doppler"]["angle_compensation"];
  AngleCompensation t;
  t.azimuth_deg = table["azimuth_deg"].as<std::vector<double>>();
  t.factor = table["factor"].as<std::vector<double>>();
  ASSERT_EQ(t.azimuth_deg.size(), 60u);
  ASSERT_EQ(t.factor.size(), 60u);
  const SimOptions sim;  // the scene runs with the default beam
  for (double az_deg = -60.0; az_deg <= 60.0; az_deg += 6.0) {
    const double gain = beam_gain(az_deg * M_PI / 180.0, 0.0, sim);
    EXPECT_NEAR(t.factor_at(az_deg) * gain, 1.0, 0.05) << "azimuth " << az_deg << " deg";
  }
  std::filesystem::remove(out);
}

TEST(RadarCalibrate, BadRangeExitsTwo) {
  const std::string cmd = kCalibrate + " --config " + kRoot + "/config/default.yaml --source sim:" + kRoot +
                          "/config/scenes/calibration_turn.yaml --range 1.0:0.5 > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

}  // namespace
}  // namespace omni
