#include "octo_server/ros/run.hpp"

#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>

#include "octo_server/live/http.hpp"
#include "octo_server/live/live_page.hpp"
#include "octo_server/live/map.hpp"
#include "octo_server/live/mapper.hpp"
#include "octo_server/live/saver.hpp"
#include "octo_server/ros/publisher.hpp"
#include "octo_server/ros/source.hpp"
#include "octo_server/run/report.hpp"
#include "radar_io/link/socket.hpp"

namespace omni {

namespace {

void say(const std::function<void(const std::string&)>& f, const std::string& line) {
  if (f) f(line);
}

std::string ms(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

}  // namespace

int run_ros(const AppConfig& config, std::unique_ptr<RadarMap> map, const RosRunOptions& o) {
  RosSource source(config, config.ros, o.ros_args, o.info, o.warn);
  LiveMap live_map(std::move(map));
  LiveMapper mapper(config, source, live_map, false);
  std::optional<MapPublisher> publisher;
  publisher.emplace(config, config.ros.publish_rate_hz, source.node(), live_map, mapper, source);
  auto report = [&](const RadarMap& snapshot, const SliceGrid&) {
    const MapperStatus m = mapper.status();
    nlohmann::json j = make_report(source.describe(), o.config_file, config, m.pipeline, snapshot,
                                   RunTiming{m.data_s, m.uptime_s}, std::nullopt);
    nlohmann::json counts = nlohmann::json::object();
    for (const auto& [name, value] : source.counters()) counts[name] = value;
    j["source_counts"] = counts;
    j["warnings"] = source.warnings();
    const LatencySummary p = publisher->publish_latency();
    j["live"] = {{"received", m.received},
                 {"processed", m.processed},
                 {"dropped", m.dropped},
                 {"source_state", to_string(m.source_state)},
                 {"latency_ms_p50", m.latency.p50_ms},
                 {"latency_ms_p99", m.latency.p99_ms},
                 {"publish_latency_ms_p50", p.p50_ms},
                 {"publish_latency_ms_p99", p.p99_ms},
                 {"publishes", publisher->publishes()},
                 {"detections_points", publisher->detections().points()}};
    return j;
  };
  mapper.set_observer(&publisher->detections());
  source.set_on_restart([&] { mapper.request_flush(); });
  MapSaver saver(config, live_map, report);
  saver.set_page(live_page_writer(mapper, source));  // every save writes PREFIX.html too, as with --http
  source.node().set_map_handlers(
      [&] {
        live_map.write([](RadarMap& m) { m.clear(); });
        mapper.clear_latency();
        mapper.clear_path();
        say(o.info, "ros: ~reset: the map is empty");
      },
      [&](const Vec3& lo, const Vec3& hi) {
        if ((lo.array() > hi.array()).any()) throw std::invalid_argument("min must be <= max on every axis");
        const std::size_t n = live_map.write([&](RadarMap& m) { return m.clear_box(lo, hi); });
        say(o.info, "ros: ~clear_bbx: " + std::to_string(n) + " voxels cleared");
        return n;
      },
      [&](bool binary) { return octomap_blob(live_map.shared_snapshot().map->tree(), binary); });

  std::optional<LiveHttpServer> http;
  if (!o.http.empty()) {
    const net::Endpoint at = net::parse_endpoint(o.http);
    http.emplace(mapper, live_map, saver, config.map);
    const std::uint16_t port = http->bind(at.host, at.port);
    say(o.info, "listening on http://" + at.host + ":" + std::to_string(port) + " (GET /status)");
  }
  mapper.start();
  source.node().start();
  publisher->start();
  if (http) http->start();
  saver.start_autosave(config.live.autosave_s);
  say(o.info, "ros: node " + source.node().name() + " running; publishing at " + ms(config.ros.publish_rate_hz) +
                  " Hz in frame " + config.bag.map_frame);
  bool ros_ended = false;
  long flushed_at = 0;  // sweeps handed out when the pipeline was last flushed
  while (!(o.stop && o.stop->load())) {
    if (!source.node().ok()) {
      ros_ended = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const long mapped = source.counts().sweeps_mapped;
    if (config.ros.flush_idle_s > 0 && mapped > flushed_at && source.idle_s() > config.ros.flush_idle_s) {
      mapper.request_flush();
      flushed_at = mapped;
      say(o.info, "ros: no radar message for " + ms(config.ros.flush_idle_s) + " s: pipeline flushed after " +
                      std::to_string(mapped) + " sweeps");
    }
  }
  say(o.info, ros_ended ? "ros: the node was shut down (rosnode kill?): saving" : "stopping: saving");
  source.node().stop_spinning();  // no service call reaches the map from here on
  if (http) http->stop();
  saver.stop_autosave();
  publisher->stop();
  mapper.stop();
  const MapperStatus m = mapper.status();
  const LatencySummary p = publisher->publish_latency();
  say(o.info, "ros: " + std::to_string(m.processed) + " sweeps mapped, " + std::to_string(m.dropped) +
                  " dropped; latency arrival -> map p50 " + ms(m.latency.p50_ms) + " ms p99 " + ms(m.latency.p99_ms) +
                  " ms; arrival -> publish p50 " + ms(p.p50_ms) + " ms p99 " + ms(p.p99_ms) + " ms over " +
                  std::to_string(p.total) + " sweeps");
  return final_save(saver, o.info, o.warn);
}

}  // namespace omni
