// The bag figure: the demo (config/default.yaml: scene side_cans, 5 ms sweeps every 10 ms, 20 s of
// driving) simulated at the raw level and recorded once as a thesis-layout bag (125 MB), then
// mapped from the file end to end: rosbag reading, decoding, range profiles, Doppler,
// reprojection and the OcTree, as `octo_server --source bag:` does.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "bench_figures.hpp"
#include "octo_server/config/loader.hpp"
#include "octo_server/pipeline/pipeline.hpp"
#include "octo_server/run/frame_reader.hpp"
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

namespace {

struct BagRun {
  double data_s = 0.0;
  double cpu_s = 0.0;  // this thread's CPU time
};

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// One mapping of the bag on this thread, geometry.free_space as given.
BagRun map_bag(bool free_space) {
  const RecordedBag& bag = recorded_bag();
  AppConfig config = bag.config;
  config.geometry.free_space = free_space;
  BagRun run;
  const double t0 = thread_cpu_s();
  BagSource source(bag.path, config.bag, config.radar, config.range_fft, config.mount);
  RadarMap map(config.map);
  MappingPipeline pipeline(pipeline_options(config), map);
  while (const std::optional<Frame> frame = source.next()) pipeline.process(*frame);
  pipeline.finish();
  map.prune();
  run.cpu_s = thread_cpu_s() - t0;
  run.data_s = source.data_seconds();
  return run;
}

}  // namespace

namespace {

// One mapping of the bag as an offline run does it: the source read by a FrameReader of
// `threads` threads, the pipeline on this one. Wall seconds, and the CPU seconds of the busier
// thread (what bounds two free cores; the queue's cost is on both clocks).
struct ThreadedRun {
  double wall_s = 0.0, critical_cpu_s = 0.0;
};
ThreadedRun threaded_mapping(int threads, double& data_s) {
  const RecordedBag& bag = recorded_bag();
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_s();
  BagSource source(bag.path, bag.config.bag, bag.config.radar, bag.config.range_fft, bag.config.mount);
  RadarMap map(bag.config.map);
  MappingPipeline pipeline(pipeline_options(bag.config), map);
  double reader_cpu_s = 0.0;
  {
    FrameReader reader(source, threads, static_cast<std::size_t>(bag.config.offline.queue_frames));
    while (const std::optional<ReadFrame> item = reader.next()) pipeline.process(item->frame);
    reader_cpu_s = reader.reader_cpu_s();
  }
  pipeline.finish();
  map.prune();
  data_s = source.data_seconds();
  ThreadedRun r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.critical_cpu_s = std::max(thread_cpu_s() - cpu0, reader_cpu_s);
  return r;
}

// One and two threads, best of three each, interleaved.
struct ThreadRuns {
  double data_s = 0.0, one_s = 1e300, two_s = 1e300, two_wall_s = 1e300;
};
const ThreadRuns& thread_runs() {
  static const ThreadRuns runs = [] {
    ThreadRuns r;
    for (int i = 0; i < 3; ++i) {
      r.one_s = std::min(r.one_s, threaded_mapping(1, r.data_s).critical_cpu_s);
      const ThreadedRun two = threaded_mapping(2, r.data_s);
      r.two_s = std::min(r.two_s, two.critical_cpu_s);
      r.two_wall_s = std::min(r.two_wall_s, two.wall_s);
    }
    return r;
  }();
  return runs;
}

}  // namespace

// Seconds of recording mapped per second of one core's CPU time, raw chain included.
double bag_cpu_realtime_factor() {
  recorded_bag();
  map_bag(true);  // warm the page cache
  const BagRun run = map_bag(true);
  return run.data_s / run.cpu_s;
}

// Seconds of recording mapped per second on two cores with offline.threads = 2 (the default):
// per CPU second of the busier thread, so other processes on the cores do not count.
double bag_realtime_factor() {
  return thread_runs().data_s / thread_runs().two_s;
}

// The same per wall second (lower when other processes hold the cores).
double bag_realtime_factor_wall() {
  return thread_runs().data_s / thread_runs().two_wall_s;
}

// The same on one thread (the baseline of the two-thread figure, same run).
double bag_realtime_factor_1thread() {
  return thread_runs().data_s / thread_runs().one_s;
}

// One thread's time over two threads' (CPU of the busier thread).
double bag_threads_ratio() {
  return thread_runs().one_s / thread_runs().two_s;
}

// The baseline of the bag's free space: CPU time with geometry.free_space over the time
// without it (best of two each, interleaved).
double bag_free_space_cost_ratio() {
  recorded_bag();
  double with = 1e300, without = 1e300;
  for (int r = 0; r < 2; ++r) {
    without = std::min(without, map_bag(false).cpu_s);
    with = std::min(with, map_bag(true).cpu_s);
  }
  return with / without;
}

}  // namespace omni::bench
