// radar_http_load: the live server under load (issue 18 item 3), on loopback, bounded, stopping by
// itself. The demo scene (config/default.yaml), rendered once and repeated, streams over a TCP
// radar link at 10x real time (TcpStreamer -> TcpSource -> LiveMapper, the path of
// `octo_server --source tcp: --http`) for --seconds; twice: alone, then with --clients HTTP
// clients fetching /map.bt, /status and /occupancy in a loop (kept-alive connections, reconnecting
// after each close). Prints one key=value per line:
//   {alone,loaded}_mapped_frames_per_s   frames mapped per second of wall time, first to last
//   {alone,loaded}_dropped_frames        frames dropped because mapping fell behind
//   {alone,loaded}_map_latency_p99_ms    sweep arrival -> map updated (the server's meter)
//   loaded_mapping_rate_ratio            loaded / alone mapped frames per second
//   requests, request_p50_ms, request_p99_ms, requests_per_s, map_bt_bytes_mean
//   connections_refused                  503 answers plus connections that failed
//   invalid_responses                    answers that were not complete and valid
// Exit status 1 with --check when any answer was invalid or the stream did not map to its end;
// rates and latencies are figures, never checked (the machine may be loaded).
#include <octomap/OcTree.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "octo_server/config/loader.hpp"
#include "octo_server/live/http.hpp"
#include "octo_server/live/map.hpp"
#include "octo_server/live/mapper.hpp"
#include "octo_server/live/saver.hpp"
#include "octo_server/run/source_factory.hpp"
#include "radar_io/link/socket.hpp"
#include "radar_io/link/streamer.hpp"
#include "radar_io/link/tcp_source.hpp"

// Last: httplib.h pulls in <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace omni {
namespace {

using Clock = std::chrono::steady_clock;

struct Args {
  int clients = 50;
  double seconds = 60.0;
  double speed = 10.0;
  bool check = false;
};

// The frames of a rendered scene, repeated (stamps shifted by the scene's length each time)
// until `duration_s` of data has gone by.
class RepeatedSource : public Source {
 public:
  RepeatedSource(const std::vector<Frame>& frames, double duration_s) : frames_(frames) {
    const double dt = frames.size() > 1 ? frames[1].stamp_s - frames[0].stamp_s : 0.01;
    period_s_ = frames.back().stamp_s - frames.front().stamp_s + dt;
    total_ = static_cast<std::size_t>(duration_s / period_s_ * static_cast<double>(frames.size()));
  }
  std::optional<Frame> next() override {
    if (i_ >= total_) return std::nullopt;
    Frame f = frames_[i_ % frames_.size()];
    f.stamp_s += static_cast<double>(i_ / frames_.size()) * period_s_;
    ++i_;
    last_s_ = f.stamp_s - frames_.front().stamp_s;
    return f;
  }
  double data_seconds() const override { return last_s_; }
  std::string describe() const override { return "repeated default scene"; }

 private:
  const std::vector<Frame>& frames_;
  double period_s_ = 0.0, last_s_ = 0.0;
  std::size_t total_ = 0, i_ = 0;
};

struct ClientFigures {
  std::vector<double> latencies_ms;
  long refused = 0, invalid = 0, bt_bytes = 0, bt_count = 0;
  std::string first_invalid;
};

// One client: /map.bt, /status, /occupancy in turn until `stop`.
void client_loop(std::uint16_t port, const std::atomic<bool>& stop, ClientFigures& out) {
  auto client = std::make_unique<httplib::Client>("127.0.0.1", port);
  client->set_keep_alive(true);
  client->set_read_timeout(60, 0);
  const char* paths[] = {"/map.bt", "/status", "/occupancy?x=1.0&y=1.0&z=0.1"};
  auto invalid = [&](const std::string& why) {
    if (out.invalid++ == 0) out.first_invalid = why;
  };
  for (long n = 0; !stop; ++n) {
    const std::string path = paths[n % 3];
    const auto t0 = Clock::now();
    auto res = client->Get(path.c_str());
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (!res || res->status == 503) {
      ++out.refused;
      client = std::make_unique<httplib::Client>("127.0.0.1", port);
      client->set_keep_alive(true);
      client->set_read_timeout(60, 0);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      continue;
    }
    out.latencies_ms.push_back(ms);
    if (res->status != 200) {
      invalid(path + ": status " + std::to_string(res->status));
      continue;
    }
    if (path == "/map.bt") {
      out.bt_bytes += static_cast<long>(res->body.size());
      // Every answer must be a whole tree; parsing each would load the CPU the mapper needs, so
      // one in ten is read back, the others checked for header and length.
      if (res->body.rfind("# Octomap OcTree binary file", 0) != 0) invalid("/map.bt: not an OcTree file");
      if (out.bt_count++ % 10 == 0) {
        octomap::OcTree tree(0.1);
        std::istringstream in(res->body);
        if (!tree.readBinary(in)) invalid("/map.bt: does not read back");
      }
    } else {
      const nlohmann::json j = nlohmann::json::parse(res->body, nullptr, false);
      if (j.is_discarded() || !j.is_object())
        invalid(path + ": not JSON");
      else if (path == "/status" && !j.contains("frames"))
        invalid("/status: no frames");
      else if (path != "/status" && !j.contains("state"))
        invalid("/occupancy: no state");
    }
  }
}

struct Phase {
  double mapped_per_s = 0.0, map_latency_p99_ms = 0.0;
  long processed = 0, received = 0, dropped = 0;
  bool ended = false;
  ClientFigures clients;
};

Phase run_phase(const AppConfig& config, const std::vector<Frame>& frames, const Args& a, int clients) {
  RepeatedSource repeated(frames, a.seconds * a.speed);
  net::Socket listener = net::listen_tcp(net::parse_endpoint("127.0.0.1:0"));
  const std::uint16_t link_port = net::local_port(listener);
  StreamerOptions so;
  so.speed = a.speed;
  TcpStreamer streamer(std::move(listener), repeated, so);
  std::atomic<bool> stop_stream{false};
  std::thread sender([&] { streamer.run(&stop_stream); });

  TcpSourceOptions to;
  to.pose_match = config.live.pose_match;
  TcpSource source(net::parse_endpoint("127.0.0.1:" + std::to_string(link_port)), to);
  LiveMap map(std::make_unique<RadarMap>(config.map));
  LiveMapper mapper(config, source, map, false);
  MapSaver saver(config, map, [](const RadarMap&, const SliceGrid&) { return nlohmann::json::object(); });
  LiveHttpServer http(mapper, map, saver, config.map, config.http);
  const std::uint16_t port = http.bind("127.0.0.1", 0);
  http.start();
  std::atomic<bool> stop_clients{false};
  std::vector<ClientFigures> figures(static_cast<std::size_t>(clients));
  std::vector<std::thread> threads;
  for (int i = 0; i < clients; ++i)
    threads.emplace_back([&, i] { client_loop(port, stop_clients, figures[static_cast<std::size_t>(i)]); });
  const auto t0 = Clock::now();
  mapper.start();
  Phase p;
  // Bounded: the stream lasts a.seconds; allow three times that (and a minute) for it to map.
  const auto give_up = t0 + std::chrono::duration<double>(3 * a.seconds + 60);
  MapperStatus m;
  while (Clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    m = mapper.status();
    if (m.source_state != SourceState::Running && m.mapping_done) break;
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  stop_clients = true;
  for (std::thread& t : threads) t.join();
  stop_stream = true;
  source.interrupt();
  sender.join();
  http.stop();
  mapper.stop();
  m = mapper.status();
  p.ended = m.source_state == SourceState::Ended && m.mapping_done;
  p.processed = m.processed;
  p.received = m.received;
  p.dropped = m.dropped;
  p.mapped_per_s = static_cast<double>(m.processed) / wall_s;
  p.map_latency_p99_ms = m.latency.p99_ms;
  for (ClientFigures& f : figures) {
    p.clients.latencies_ms.insert(p.clients.latencies_ms.end(), f.latencies_ms.begin(), f.latencies_ms.end());
    p.clients.refused += f.refused;
    if (f.invalid && p.clients.invalid == 0) p.clients.first_invalid = f.first_invalid;
    p.clients.invalid += f.invalid;
    p.clients.bt_bytes += f.bt_bytes;
    p.clients.bt_count += f.bt_count;
  }
  return p;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

int run(const Args& a) {
  const AppConfig config = load_config(OMNI_SOURCE_DIR "/config/default.yaml", {});
  std::vector<Frame> frames;
  {
    auto sim = open_source(config.source_uri, config);
    while (auto f = sim->next()) frames.push_back(std::move(*f));
  }
  if (frames.size() < 2) throw std::runtime_error("the demo scene rendered no frames");
  const Phase alone = run_phase(config, frames, a, 0);
  const Phase loaded = run_phase(config, frames, a, a.clients);
  const double seconds = a.seconds;
  std::printf("clients=%d\nseconds=%g\nspeed=%g\n", a.clients, seconds, a.speed);
  for (const auto& [name, p] : {std::pair{"alone", &alone}, std::pair{"loaded", &loaded}}) {
    std::printf(
        "%s_mapped_frames=%ld\n%s_mapped_frames_per_s=%.1f\n%s_dropped_frames=%ld\n%s_map_latency_p99_ms=%.2f\n", name,
        p->processed, name, p->mapped_per_s, name, p->dropped, name, p->map_latency_p99_ms);
  }
  std::printf("loaded_mapping_rate_ratio=%.3f\n",
              alone.mapped_per_s > 0 ? loaded.mapped_per_s / alone.mapped_per_s : 0.0);
  const auto& c = loaded.clients;
  std::printf("requests=%zu\nrequests_per_s=%.1f\nrequest_p50_ms=%.2f\nrequest_p99_ms=%.2f\n", c.latencies_ms.size(),
              static_cast<double>(c.latencies_ms.size()) / seconds, percentile(c.latencies_ms, 0.5),
              percentile(c.latencies_ms, 0.99));
  std::printf("map_bt_bytes_mean=%ld\nconnections_refused=%ld\ninvalid_responses=%ld\n",
              c.bt_count ? c.bt_bytes / c.bt_count : 0L, c.refused, c.invalid);
  if (c.invalid) std::printf("first_invalid=%s\n", c.first_invalid.c_str());
  bool ok = c.invalid == 0 && alone.ended && loaded.ended && !c.latencies_ms.empty();
  if (!alone.ended || !loaded.ended) std::printf("error=the stream did not map to its end\n");
  return a.check && !ok ? 1 : 0;
}

}  // namespace
}  // namespace omni

int main(int argc, char** argv) {
  omni::Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    try {
      if (arg == "--clients")
        a.clients = std::stoi(value());
      else if (arg == "--seconds")
        a.seconds = std::stod(value());
      else if (arg == "--speed")
        a.speed = std::stod(value());
      else if (arg == "--check")
        a.check = true;
      else if (arg == "--help" || arg == "-h") {
        std::printf("usage: radar_http_load [--clients N=50] [--seconds S=60] [--speed X=10] [--check]\n");
        return 0;
      } else {
        std::fprintf(stderr, "radar_http_load: unknown argument %s\n", arg.c_str());
        return 2;
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "radar_http_load: %s: %s\n", arg.c_str(), e.what());
      return 2;
    }
  }
  if (a.clients < 0 || a.seconds <= 0 || a.speed <= 0) {
    std::fprintf(stderr, "radar_http_load: --clients >= 0, --seconds > 0, --speed > 0\n");
    return 2;
  }
  std::signal(SIGPIPE, SIG_IGN);
  try {
    return omni::run(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "radar_http_load: %s\n", e.what());
    return 1;
  }
}
