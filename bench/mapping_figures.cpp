// Figures of the mapping stage against its baseline measured in the same run: each shipped scene
// (config/*.yaml with a sim: source) simulated once, its frames kept, then mapped with free space
// off and on; the cost ratio is (time with) / (time without). Both runs map the same frames in
// the same process, so the machine's load moves both alike.
#include <ctime>
#include <string>
#include <vector>

#include "bench_figures.hpp"
#include "octo_server/config/loader.hpp"
#include "octo_server/pipeline/pipeline.hpp"
#include "octo_server/run/source_factory.hpp"

namespace omni::bench {
namespace {

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct SceneFrames {
  AppConfig config;
  std::vector<Frame> frames;
};

SceneFrames simulate(const std::string& config_name) {
  SceneFrames s;
  s.config = load_config(std::string(OMNI_SOURCE_DIR "/config/") + config_name + ".yaml", {});
  const std::unique_ptr<Source> source = open_source(s.config.source_uri, s.config);
  while (std::optional<Frame> frame = source->next()) s.frames.push_back(std::move(*frame));
  return s;
}

// CPU seconds of this thread to map the frames with geometry.free_space = free_space.
double mapping_seconds(const SceneFrames& s, bool free_space) {
  AppConfig config = s.config;
  config.geometry.free_space = free_space;
  RadarMap map(config.map);
  MappingPipeline pipeline(pipeline_options(config), map);
  const double t0 = thread_cpu_s();
  for (const Frame& frame : s.frames) pipeline.process(frame);
  pipeline.finish();
  map.prune();
  return thread_cpu_s() - t0;
}

// Best of `repeats` mappings with free space over the best of `repeats` without, the two
// interleaved so that a burst of load hits both.
double cost_ratio(const std::string& config_name, int repeats = 2) {
  const SceneFrames s = simulate(config_name);
  double with = 1e300, without = 1e300;
  for (int r = 0; r < repeats; ++r) {
    without = std::min(without, mapping_seconds(s, false));
    with = std::min(with, mapping_seconds(s, true));
  }
  return with / without;
}

}  // namespace

double free_space_cost_ratio_default() {
  return cost_ratio("default");
}
double free_space_cost_ratio_forward() {
  return cost_ratio("forward");
}
double free_space_cost_ratio_demo_drone() {
  return cost_ratio("demo_drone");
}
double free_space_cost_ratio_demo_two_sensor() {
  return cost_ratio("demo_two_sensor");
}

}  // namespace omni::bench
