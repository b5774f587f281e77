// The live-server figures: the demo scene (config/default.yaml) at the RDK's fastest setting,
// 0.5 ms sweeps back to back (2000 sweeps/s), as the server meets them on a robot: raw packed
// RadarEcho messages (one sweep each) and odometry poses arrive over a loopback TCP link in the
// wire format of radar_io/link/wire.hpp and go through the whole live path (TcpSource: packet decoding,
// echo decoding, the range transform, pose matching; then LiveMapper: source thread, bounded
// queue, mapping thread, the map's write lock, the meters).
//   live_latency_p50_ms / _p99_ms: packets sent at 2000 sweeps/s in real time; latency from a
//     sweep's bytes reaching the host to the map updated with it (the server's own measurement).
//   live_cpu_sweeps_per_s_at_10x: sweeps mapped per second of the server's CPU time (the
//     process's minus the sending thread's) while the link delivers at 10x the RDK's rate
//     (20000 sweeps/s) on unpinned cores and nothing is dropped. Paced, not flooded: a flood
//     parks thousands of frames in the queue, and the allocator's page faults for them (about
//     half the CPU here) are not what a server keeping up pays.
//   live_max_sweeps_per_s: the stream offered at 20x real time (40000 sweeps/s) with the
//     server's threads pinned to one CPU (the sender to another when there is one: the radar
//     link is outside the server) and the default queue: sweeps mapped per second of wall
//     time, from the first packet to the last sweep mapped. TCP holds the sender back to what
//     the server takes, so this is the most one core sustains (goal: 20000, 10x the RDK).
//     Best of three runs, as the CPU-time figures.
//   live_mapping_only_sweeps_per_s: the same from pre-rendered range profiles in memory at
//     the same pace (no link, no raw chain): what mapping alone costs, for comparison.
#include <sched.h>

#include <chrono>
#include <ctime>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "bench_figures.hpp"
#include "octo_server/config/loader.hpp"
#include "octo_server/live/mapper.hpp"
#include "octo_server/run/source_factory.hpp"
#include "radar_io/core/record_sink.hpp"
#include "radar_io/link/socket.hpp"
#include "radar_io/link/wire.hpp"

namespace omni::bench {
namespace {

constexpr std::size_t kFrames = 4000;   // 2 s of sweeps at 2000/s
constexpr double kMaxRateSpeed = 10.0;  // live_cpu_sweeps_per_s_at_10x streams at 10x real time
constexpr double kOneCoreOffer = 20.0;  // live_max_sweeps_per_s offers 20x
const std::vector<std::string> kFastSweeps = {"radar.t_sweep_s=0.0005", "sim.sweep_period_s=0.0005",
                                              "live.queue_frames=4096"};

// The raw messages and poses of the simulated scene, as the link carries them.
class PacketRecorder : public RecordSink {
 public:
  struct Timed {
    double stamp_s;
    std::vector<std::uint8_t> bytes;
  };
  void on_echo(const RadarEcho& echo) override { packets.push_back({echo.stamp_s, wire::encode(echo, seq_++)}); }
  void on_odometry(double stamp_s, const Iso3& T_odom_base) override {
    PoseSample p;
    p.stamp_s = stamp_s;
    p.p_frame_base = T_odom_base.translation();
    p.q_frame_base = Eigen::Quaterniond(T_odom_base.linear());
    packets.push_back({stamp_s, wire::encode(p, seq_++)});
  }
  void on_map_odom(double, const Iso3&) override {}
  std::vector<Timed> packets;
  std::uint32_t seq_ = 0;
};

struct RawStream {
  AppConfig config;
  std::vector<PacketRecorder::Timed> packets;  // echo, pose, echo, pose, ...
  std::vector<std::uint8_t> end_of_stream;
};

const RawStream& raw_stream() {
  static const RawStream stream = [] {
    RawStream s;
    std::vector<std::string> set = kFastSweeps;
    set.push_back("sim.level=raw");
    s.config = load_config(OMNI_SOURCE_DIR "/config/default.yaml", set);
    auto sim = open_source(s.config.source_uri, s.config);
    PacketRecorder recorder;
    if (!sim->attach_recorder(&recorder)) throw std::logic_error("live figures: the simulator records nothing");
    for (std::size_t n = 0; n < kFrames; ++n)
      if (!sim->next()) throw std::logic_error("live figures: the scene is too short");
    s.packets = std::move(recorder.packets);
    s.end_of_stream = wire::encode(wire::EndOfStream{}, recorder.seq_);
    return s;
  }();
  return stream;
}

double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Serves the raw stream to one client on `listener`, paced at the stamps divided by `speed`,
// then the end-of-stream packet.
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void serve(const net::Socket& listener, const RawStream& s, double speed) {
  net::Socket client = net::accept_tcp(listener, 30.0);
  if (!client.valid()) throw std::runtime_error("live figures: the server did not connect");
  const auto t0 = std::chrono::steady_clock::now();
  const double stamp0 = s.packets.front().stamp_s;
  std::string error;
  for (const PacketRecorder::Timed& p : s.packets) {
    std::this_thread::sleep_until(t0 + std::chrono::duration<double>((p.stamp_s - stamp0) / speed));
    if (!net::send_all(client, p.bytes, 30.0, error)) throw std::runtime_error("live figures: " + error);
  }
  if (!net::send_all(client, s.end_of_stream, 30.0, error)) throw std::runtime_error("live figures: " + error);
  // Keep the connection until the server has read everything (it closes first).
  std::uint8_t sink[64];
  std::size_t n = 0;
  while (net::receive_some(client, sink, 30.0, n, error) == net::IoStatus::Data) {
  }
}

// The raw stream at `speed` x real time through TcpSource and LiveMapper; returns the mapper's
// final status and the process CPU seconds the run took (wall seconds when one_core).
std::pair<MapperStatus, double> run_raw_link(double speed, bool one_core = false) {
  const RawStream& s = raw_stream();
  net::Socket listener = net::listen_tcp(net::parse_endpoint("127.0.0.1:0"));
  AppConfig config = s.config;
  cpu_set_t all_cpus, server_cpu, sender_cpu;
  CPU_ZERO(&all_cpus);
  CPU_ZERO(&server_cpu);
  CPU_ZERO(&sender_cpu);
  if (one_core) {
    // The server's threads (started from here on) inherit the main thread's CPU; the sender
    // takes the next CPU when there is one.
    if (sched_getaffinity(0, sizeof all_cpus, &all_cpus) != 0)
      throw std::runtime_error("live figures: sched_getaffinity");
    int picked = 0;
    for (int c = 0; c < CPU_SETSIZE && picked < 2; ++c)
      if (CPU_ISSET(c, &all_cpus)) CPU_SET(c, picked++ == 0 ? &server_cpu : &sender_cpu);
    if (picked < 2) sender_cpu = server_cpu;
    if (sched_setaffinity(0, sizeof server_cpu, &server_cpu) != 0)
      throw std::runtime_error("live figures: sched_setaffinity");
    config.live.queue_frames = LiveOptions{}.queue_frames;
  }
  config.source_uri = "tcp:127.0.0.1:" + std::to_string(net::local_port(listener));
  std::exception_ptr sender_error;
  double sender_cpu_s = 0.0;
  std::thread sender([&] {
    try {
      if (one_core) sched_setaffinity(0, sizeof sender_cpu, &sender_cpu);
      serve(listener, s, speed);
    } catch (...) {
      sender_error = std::current_exception();
    }
    sender_cpu_s = thread_cpu_s();
  });
  const double cpu0 = process_cpu_s();
  const auto wall0 = std::chrono::steady_clock::now();
  MapperStatus status;
  {
    auto source = open_source(config.source_uri, config);
    LiveMap map(std::make_unique<RadarMap>(config.map));
    LiveMapper mapper(config, *source, map, false);  // a live source: never paced, drops when behind
    mapper.start();
    const bool done = mapper.wait_done(600.0);
    mapper.stop();
    status = mapper.status();
    if (!done) {
      sender.join();
      throw std::runtime_error("live figures: mapping did not finish");
    }
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  sender.join();
  const double cpu_s = process_cpu_s() - cpu0 - sender_cpu_s;
  if (one_core) sched_setaffinity(0, sizeof all_cpus, &all_cpus);
  if (sender_error) std::rethrow_exception(sender_error);
  if (!one_core && status.processed != static_cast<long>(kFrames))
    throw std::runtime_error("live figures: " + std::to_string(status.processed) + " of " + std::to_string(kFrames) +
                             " sweeps mapped (" + std::to_string(status.dropped) + " dropped)");
  return {status, one_core ? wall_s : cpu_s};
}

// The latency of one real-time run at 2000 sweeps/s (run once, shared by both figures).
const LatencySummary& realtime_latency() {
  static const LatencySummary latency = run_raw_link(1.0).first.latency;
  return latency;
}

// Pre-rendered profile frames as a recorded source, handed out at their stamps / speed.
class MemorySource : public Source {
 public:
  MemorySource(const std::vector<Frame>& frames, double speed) : frames_(frames), speed_(speed) {}
  std::optional<Frame> next() override {
    if (i_ >= frames_.size()) return std::nullopt;
    std::this_thread::sleep_until(t0_ +
                                  std::chrono::duration<double>((frames_[i_].stamp_s - frames_[0].stamp_s) / speed_));
    return frames_[i_++];
  }
  double data_seconds() const override { return 0.0; }
  std::string describe() const override { return "memory"; }

 private:
  const std::vector<Frame>& frames_;
  double speed_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  std::size_t i_ = 0;
};

}  // namespace

double live_latency_p50_ms() {
  return realtime_latency().p50_ms;
}

double live_latency_p99_ms() {
  return realtime_latency().p99_ms;
}

double live_cpu_sweeps_per_s_at_10x() {
  double best = 0.0;
  for (int run = 0; run < 3; ++run) {
    const auto [status, cpu_s] = run_raw_link(kMaxRateSpeed);
    best = std::max(best, static_cast<double>(status.processed) / cpu_s);
  }
  return best;
}

double live_max_sweeps_per_s() {
  double best = 0.0;
  for (int run = 0; run < 3; ++run) {  // the best of three: the first also pays the warm-up
    const auto [status, wall_s] = run_raw_link(kOneCoreOffer, true);
    best = std::max(best, static_cast<double>(status.processed) / wall_s);
  }
  return best;
}

double live_mapping_only_sweeps_per_s() {
  const AppConfig config = load_config(OMNI_SOURCE_DIR "/config/default.yaml", kFastSweeps);
  std::vector<Frame> frames;
  auto sim = open_source(config.source_uri, config);
  while (frames.size() < kFrames)
    if (auto f = sim->next())
      frames.push_back(std::move(*f));
    else
      throw std::logic_error("live figures: the scene is too short");
  double best = 0.0;
  for (int run = 0; run < 3; ++run) {
    MemorySource source(frames, kMaxRateSpeed);
    LiveMap map(std::make_unique<RadarMap>(config.map));
    const double cpu0 = process_cpu_s();
    LiveMapper mapper(config, source, map, false);
    mapper.start();
    if (!mapper.wait_done(600.0)) throw std::runtime_error("live figures: mapping did not finish");
    mapper.stop();
    const double cpu_s = process_cpu_s() - cpu0;
    if (mapper.status().dropped != 0) throw std::runtime_error("live figures: sweeps were dropped");
    best = std::max(best, static_cast<double>(mapper.status().processed) / cpu_s);
  }
  return best;
}

}  // namespace omni::bench
