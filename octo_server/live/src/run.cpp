#include "octo_server/live/run.hpp"

#include <chrono>
#include <thread>

#include "octo_server/eval/quality.hpp"
#include "octo_server/live/http.hpp"
#include "octo_server/live/live_page.hpp"
#include "octo_server/live/map.hpp"
#include "octo_server/live/mapper.hpp"
#include "octo_server/live/saver.hpp"
#include "octo_server/live/status.hpp"
#include "octo_server/run/report.hpp"

namespace omni {
namespace {

void say(const std::function<void(const std::string&)>& f, const std::string& line) {
  if (f) f(line);
}

}  // namespace

int run_live(const AppConfig& config, Source& source, std::unique_ptr<RadarMap> map, const LiveRunOptions& o) {
  LiveMap live_map(std::move(map));
  LiveMapper mapper(config, source, live_map, o.realtime);
  auto report = [&](const RadarMap& snapshot, const SliceGrid& slice) {
    const MapperStatus m = mapper.status();
    std::optional<Quality> quality;
    // The truth is complete (and no longer written) once the source thread saw the end.
    if (m.source_state == SourceState::Ended && source.truth())
      quality = evaluate_quality(slice, *source.truth(), config.radar.max_range_m, config.geometry.fov_azimuth_deg);
    nlohmann::json j = make_report(source.describe(), o.config_file, config, m.pipeline, snapshot,
                                   RunTiming{m.data_s, m.uptime_s}, quality);
    j["live"] = {{"received", m.received},
                 {"processed", m.processed},
                 {"dropped", m.dropped},
                 {"source_state", to_string(m.source_state)},
                 {"latency_ms_p50", m.latency.p50_ms},
                 {"latency_ms_p99", m.latency.p99_ms}};
    return j;
  };
  MapSaver saver(config, live_map, report);
  saver.set_page(
      live_page_writer(mapper, source));  // every save (POST /save, autosave, the last) writes PREFIX.html too
  LiveHttpServer http(mapper, live_map, saver, config.map, config.http);
  const std::uint16_t port = http.bind(o.http_host, o.http_port);
  say(o.info, "listening on http://" + o.http_host + ":" + std::to_string(port) + " (GET /status)");
  if (http.token_generated() && o.announce_token)
    o.announce_token(http.token());
  else if (!http.token().empty())
    say(o.info, "POST /save, /reset, /clear_bbox require the token of http.token");

  mapper.start();
  http.start();
  saver.start_autosave(config.live.autosave_s);
  const auto t0 = std::chrono::steady_clock::now();
  bool told_end = false;
  while (!(o.stop && o.stop->load())) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const MapperStatus m = mapper.status();
    const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (told_end) continue;
    if (o.progress) o.progress->update(-1.0, m.data_s, elapsed_s, m.pipeline.mapped);
    if (m.source_state != SourceState::Running && m.mapping_done) {
      told_end = true;
      if (o.progress) o.progress->done(m.data_s, elapsed_s, m.pipeline.mapped);
      if (m.source_state == SourceState::Failed)
        say(o.warn, "source failed: " + m.source_error + " (still serving the map)");
      else
        say(o.info, "source ended after " + std::to_string(m.received) + " frames; serving the map until stopped");
    }
  }

  http.stop();
  saver.stop_autosave();
  mapper.stop();
  const MapperStatus m = mapper.status();
  if (m.dropped > 0) say(o.warn, std::to_string(m.dropped) + " frames were dropped because mapping fell behind");
  const int saved = final_save(saver, o.info, o.warn);
  return m.source_state == SourceState::Failed ? 1 : saved;
}

}  // namespace omni
