#include "octo_server/live/status.hpp"

namespace omni {
namespace {

nlohmann::json link_json(const LinkStatus& l) {
  nlohmann::json counters = nlohmann::json::object();
  for (const auto& [name, value] : l.counters) counters[name] = value;
  return {{"connected", l.connected},     {"packets", l.packets},       {"rejected", l.rejected},
          {"disconnects", l.disconnects}, {"reconnects", l.reconnects}, {"sweeps_without_pose", l.sweeps_without_pose},
          {"counters", counters},         {"last_error", l.last_error}};
}

}  // namespace

nlohmann::json live_status_json(const std::string& source, const MapperStatus& m, const SaverStatus& s,
                                const MapFacts& map) {
  nlohmann::json j;
  j["uptime_s"] = m.uptime_s;
  j["source"] = {{"uri", source},
                 {"state", to_string(m.source_state)},
                 {"error", m.source_error},
                 {"data_s", m.data_s},
                 {"mapping_done", m.mapping_done}};
  j["frames"] = {
      {"received", m.received},         {"processed", m.processed},           {"dropped", m.dropped},
      {"last_stamp_s", m.last_stamp_s}, {"mapping_errors", m.mapping_errors}, {"last_mapping_error", m.mapping_error}};
  j["queue"] = {{"depth", m.queue_depth}, {"capacity", m.queue_capacity}, {"high_water", m.queue_high_water}};
  j["rates"] = {{"received_per_s", m.received_per_s}, {"processed_per_s", m.processed_per_s}};
  j["latency_ms"] = {{"p50", m.latency.p50_ms}, {"p95", m.latency.p95_ms},     {"p99", m.latency.p99_ms},
                     {"max", m.latency.max_ms}, {"window", m.latency.samples}, {"total", m.latency.total}};
  if (m.link) j["link"] = link_json(*m.link);
  j["pipeline"] = {{"frames", m.pipeline.frames},
                   {"detections", m.pipeline.detections},
                   {"mapped", m.pipeline.mapped},
                   {"voxel_updates", m.pipeline.voxel_updates}};
  j["map"] = {{"resolution_m", map.resolution_m},
              {"nodes", map.nodes},
              {"updates", map.updates},
              {"rejected", map.rejected},
              {"version", map.version},
              {"last_snapshot_ms", map.last_snapshot_ms},
              {"snapshot_copies", map.snapshots.copies},
              {"snapshot_reuses", map.snapshots.reuses},
              {"bodies_serialized", map.bodies_made},
              {"bodies_reused", map.bodies_reused}};
  j["saves"] = {{"count", s.saves},
                {"autosaves", s.autosaves},
                {"failures", s.failures},
                {"last_prefix", s.last_prefix},
                {"last_age_s", s.last_save_age_s},
                {"last_error", s.last_error}};
  return j;
}

}  // namespace omni
