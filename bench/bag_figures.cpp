// The bag figure: the demo (config/default.yaml: scene side_cans, 5 ms sweeps every 10 ms, 20 s of
// driving) simulated at the raw level and recorded once as a thesis-layout bag (125 MB), then
// mapped from the file end to end: rosbag reading, decoding, range profiles, Doppler,
// reprojection and the OcTree, as `octo_server --source bag:` does.
#include <unistd.h>

#include <filesystem>
#include <stdexcept>

#include "bench_figures.hpp"
#include "octo_server/config/loader.hpp"
#include "octo_server/pipeline/pipeline.hpp"
#include "radar_io/bag/source.hpp"
#include "radar_io/bag/writer.hpp"
#include "sim/source.hpp"

namespace omni::bench {
namespace {

namespace fs = std::filesystem;

struct RecordedBag {
  std::string path;
  AppConfig config;
  ~RecordedBag() { fs::remove(path); }
};

const RecordedBag& recorded_bag() {
  static RecordedBag bag;  // filled in place: its destructor removes the file
  if (!bag.path.empty()) return bag;
  bag.config = load_config(OMNI_SOURCE_DIR "/config/default.yaml", {"sim.level=raw"});
  SimSource sim(load_scene(bag.config.source_uri.substr(4)), bag.config.radar, bag.config.mount, bag.config.sim,
                bag.config.range_fft);
  bag.path = (fs::temp_directory_path() / ("radar_bench_" + std::to_string(::getpid()) + ".bag")).string();
  BagWriter writer(bag.path, bag.config.bag);
  if (!sim.attach_recorder(&writer)) throw std::logic_error("bag_realtime_factor: the simulator cannot record");
  while (sim.next()) {
  }
  writer.close();
  return bag;
}

}  // namespace

// Seconds of recording mapped per second of one core's CPU time, raw chain included.
double bag_realtime_factor() {
  const RecordedBag& bag = recorded_bag();
  double data_s = 0.0;
  const double s = seconds_per_call(
      [&] {
        BagSource source(bag.path, bag.config.bag, bag.config.radar, bag.config.range_fft, bag.config.mount);
        RadarMap map(bag.config.map);
        MappingPipeline pipeline(pipeline_options(bag.config), map);
        while (const std::optional<Frame> frame = source.next()) pipeline.process(*frame);
        pipeline.finish();
        data_s = source.data_seconds();
      },
      1);
  return data_s / s;
}

}  // namespace omni::bench
