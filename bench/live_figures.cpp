// The live-server figures: the demo scene (config/default.yaml) at the RDK's fastest setting,
// 0.5 ms sweeps back to back (2000 sweeps/s), fed as whole frames through the live path
// (LiveMapper: source thread, bounded queue, mapping thread, the map's write lock, the meters).
//   live_latency_p50_ms / _p99_ms: sweeps arriving at 2000/s in real time; latency from a
//     sweep's arrival to the map updated with it (wall clock, the server's own measurement).
//   live_max_sweeps_per_s: sweeps mapped per second of the process's CPU time with the queue
//     never empty and nothing dropped: the rate one core sustains.
#include <ctime>
#include <optional>
#include <stdexcept>
#include <vector>

#include "bench_figures.hpp"
#include "octo_server/config_loader.hpp"
#include "octo_server/live_mapper.hpp"
#include "octo_server/source_factory.hpp"

namespace omni::bench {
namespace {

constexpr std::size_t kFrames = 4000;  // 2 s of sweeps at 2000/s

struct FastStream {
  AppConfig config;
  std::vector<Frame> frames;
};

const FastStream& fast_stream() {
  static const FastStream stream = [] {
    FastStream s;
    s.config = load_config(OMNI_SOURCE_DIR "/config/default.yaml",
                           {"radar.t_sweep_s=0.0005", "sim.sweep_period_s=0.0005", "live.queue_frames=4096"});
    auto sim = open_source(s.config.source_uri, s.config);
    while (s.frames.size() < kFrames)
      if (auto f = sim->next()) s.frames.push_back(std::move(*f));
      else break;
    if (s.frames.size() < kFrames) throw std::logic_error("live figures: the scene is too short");
    return s;
  }();
  return stream;
}

// Pre-rendered frames as a source; `live` makes it a LiveSource (mapping drops when behind).
template <class Base>
class MemorySource : public Base {
 public:
  explicit MemorySource(const std::vector<Frame>& frames) : frames_(frames) {}
  std::optional<Frame> next() override {
    if (i_ >= frames_.size()) return std::nullopt;
    return frames_[i_++];
  }
  double data_seconds() const override { return 0.0; }
  std::string describe() const override { return "memory"; }

 private:
  const std::vector<Frame>& frames_;
  std::size_t i_ = 0;
};

class LiveMemorySource : public MemorySource<LiveSource> {
 public:
  using MemorySource<LiveSource>::MemorySource;
  void interrupt() override {}
  LinkStatus link_status() const override { return {}; }
};

double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Maps the whole stream through a LiveMapper and returns its final status.
MapperStatus run_live(Source& source, bool realtime) {
  const FastStream& s = fast_stream();
  LiveMap map(std::make_unique<RadarMap>(s.config.map));
  LiveMapper mapper(s.config, source, map, realtime);
  mapper.start();
  if (!mapper.wait_done(600.0)) throw std::runtime_error("live figures: mapping did not finish");
  mapper.stop();
  return mapper.status();
}

// The latency of one real-time run at 2000 sweeps/s (run once, shared by both figures).
const LatencySummary& realtime_latency() {
  static const LatencySummary latency = [] {
    LiveMemorySource source(fast_stream().frames);
    const MapperStatus status = run_live(source, true);
    if (status.processed != static_cast<long>(kFrames)) throw std::runtime_error("live figures: sweeps were dropped");
    return status.latency;
  }();
  return latency;
}

}  // namespace

double live_latency_p50_ms() { return realtime_latency().p50_ms; }

double live_latency_p99_ms() { return realtime_latency().p99_ms; }

double live_max_sweeps_per_s() {
  const std::vector<Frame>& frames = fast_stream().frames;
  double best = 0.0;
  for (int run = 0; run < 3; ++run) {
    MemorySource<Source> source(frames);  // recorded: the source waits for room, nothing drops
    const double cpu0 = process_cpu_s();
    const MapperStatus status = run_live(source, false);
    const double cpu_s = process_cpu_s() - cpu0;
    if (status.dropped != 0) throw std::runtime_error("live figures: sweeps were dropped");
    best = std::max(best, static_cast<double>(status.processed) / cpu_s);
  }
  return best;
}

}  // namespace omni::bench
