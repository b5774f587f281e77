// The default scene mapped from the raw level: packed one-bit echoes -> decoder -> fast range
// transform -> Doppler -> map, with the floors the profile level meets (test_end_to_end.cpp).
#include <gtest/gtest.h>

#include "octo_server/config/loader.hpp"
#include "octo_server/run/offline_run.hpp"
#include "octo_server/run/source_factory.hpp"
#include "support/scene_run.hpp"

namespace omni {
namespace {

const std::string kRoot = OMNI_SOURCE_DIR;

TEST(RawEndToEnd, DefaultSceneFromPackedEchoesMeetsTheQualityFloors) {
  // The configured 5 ms sweeps (the RIC60A's default), so the default fast transform serves.
  const RunResult r = test::map_config(kRoot + "/config/default.yaml", {"sim.level=raw"});
  std::printf("raw level: precision %.3f\n", r.quality ? r.quality->precision : -1.0);
  test::expect_default_scene_floors(r);
}

TEST(RawEndToEnd, RangeTransformAndRawKeysAreConfigurable) {
  const std::string file = kRoot + "/config/default.yaml";
  EXPECT_EQ(load_config(file, {}).range_fft.mode, RangeFftMode::Fast);
  const AppConfig full = load_config(file, {"sim.level=raw", "radar.range_fft=full", "sim.raw_crosstalk_v=0.5"});
  EXPECT_EQ(full.range_fft.mode, RangeFftMode::Full);
  EXPECT_EQ(full.sim.level, SimLevel::Raw);
  EXPECT_DOUBLE_EQ(full.sim.raw_crosstalk_v, 0.5);
  try {
    load_config(file, {"radar.range_fft=fastest"});
    ADD_FAILURE() << "accepted radar.range_fft=fastest";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("radar.range_fft"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_config(file, {"sim.raw_crosstalk_v=4"}), ConfigError);
  // Three receivers are not a RIC60A: the raw level refuses them as a source error (exit 2).
  const AppConfig rx3 = load_config(file, {"sim.level=raw", "sim.receivers=3"});
  EXPECT_THROW(open_source(rx3.source_uri, rx3), SourceError);
}

}  // namespace
}  // namespace omni
