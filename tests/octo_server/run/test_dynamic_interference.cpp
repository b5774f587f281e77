// Scene-level guards of the Doppler stage: an interference burst and a cat that runs faster
// than the robot never reach the map.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "octo_server/config/loader.hpp"
#include "octo_server/pipeline/pipeline.hpp"
#include "octo_server/run/source_factory.hpp"
#include "sim/profile_render.hpp"

namespace omni {
namespace {

const std::string kConfig = std::string(OMNI_SOURCE_DIR) + "/config/default.yaml";

using KeySet = std::set<std::tuple<int, int, int>>;

KeySet occupied_keys(const RadarMap& map) {
  KeySet keys;
  const auto& tree = map.tree();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const auto k = it.getKey();
    keys.insert({k[0], k[1], k[2]});
  }
  return keys;
}

// Maps the default scene; `edit` may change a frame (return false to drop it).
template <class Edit>
KeySet map_default_scene(Edit edit, PipelineStats* stats = nullptr) {
  const AppConfig config = load_config(kConfig, {});
  auto source = open_source(config.source_uri, config);
  RadarMap map(config.map);
  MappingPipeline pipeline(pipeline_options(config), map);
  int index = 0;
  while (auto frame = source->next()) {
    if (edit(*frame, index++)) pipeline.process(*frame);
  }
  pipeline.finish();
  if (stats) *stats = pipeline.stats();
  return occupied_keys(map);
}

bool in_burst(int index) {
  return index >= 800 && index < 830;
}

TEST(InterferenceGuard, BurstNeverReachesTheMap) {
  std::mt19937_64 rng(9);
  std::normal_distribution<float> g(0.0f, 0.05f);  // ~28 dB above the scene's noise floor
  PipelineStats stats;
  const KeySet with_burst = map_default_scene(
      [&](Frame& f, int i) {
        if (in_burst(i))
          for (auto* s : {&f.profile.rx1_up, &f.profile.rx2_up, &f.profile.rx1_down, &f.profile.rx2_down})
            for (cfloat& c : *s) c += cfloat(g(rng), g(rng));
        return true;
      },
      &stats);
  const KeySet without = map_default_scene([](Frame&, int i) { return !in_burst(i); });
  EXPECT_EQ(stats.interfered_sweeps, 30);
  EXPECT_EQ(with_burst, without);
}

TEST(DynamicTargets, ACatFasterThanTheRobotNeverReachesTheMap) {
  // The robot drives at 0.2 m/s along +x; a cat starts 3.2 m ahead-left of the radar and runs
  // towards it at 0.32 m/s (1.6 v_R, inside LocSearchArea so it is tracked), then slows to
  // 0.1 m/s for the rest of the run.
  const AppConfig config = load_config(kConfig, {});
  const double lambda = config.radar.wavelength_m();
  auto cat_range = [](double t) { return t < 6.0 ? 3.2 - 0.32 * t : 3.2 - 0.32 * 6.0 - 0.1 * (t - 6.0); };
  PipelineStats stats;
  const KeySet with_cat = map_default_scene(
      [&](Frame& f, int) {
        const double r = cat_range(f.stamp_s);
        const double bin = r / f.profile.bin_m;
        const std::complex<double> a = std::polar(0.2, -4.0 * M_PI * r / lambda);
        add_tone(f.profile.rx1_up, bin, a);
        add_tone(f.profile.rx1_down, bin, a);
        add_tone(f.profile.rx2_up, bin, a);  // on boresight: no phase between receivers
        add_tone(f.profile.rx2_down, bin, a);
        return true;
      },
      &stats);
  const KeySet without = map_default_scene([](Frame&, int) { return true; });
  EXPECT_GE(stats.doppler.dynamic_tracks, 1);
  EXPECT_GT(stats.doppler.suppressed_dynamic, 10);  // still tracked after slowing down
  // A cat mistaken for a static reflector would add a trail of voxels at its range; the map
  // may differ from the cat-free map only where the cat's echo overlapped another target's.
  std::size_t extra = 0;
  for (const auto& key : with_cat) extra += without.count(key) ? 0 : 1;
  EXPECT_LE(extra, without.size() / 50) << "voxels added by the cat: " << extra;
}

}  // namespace
}  // namespace omni
