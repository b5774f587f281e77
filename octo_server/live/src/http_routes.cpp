#include "http_routes.hpp"

#include "octo_server/export/atomic_file.hpp"
#include "octo_server/export/exports.hpp"
#include "octo_server/live/status.hpp"
#include "octo_server/map/slice.hpp"

namespace omni {
namespace {

// The request's reading (octo_server/live/http_parse.hpp).
double number_param(const HttpRequest& r, const std::string& name) {
  return query_number(r.params, name);
}
nlohmann::json body_object(const HttpRequest& r, std::initializer_list<const char*> allowed) {
  return omni::body_object(r.body, allowed);
}
Vec3 point_of(const nlohmann::json& j, const char* name) {
  return body_point(j, name);
}

HttpReply bytes_reply(std::string body, const char* type) {
  return {200, type, std::move(body)};
}

}  // namespace

HttpReply json_reply(int status, const nlohmann::json& body) {
  return {status, "application/json", body.dump()};
}

LiveRoutes::LiveRoutes(LiveMapper& mapper, LiveMap& map, MapSaver& saver, const MapOptions& options)
    : mapper_(mapper), map_(map), saver_(saver), options_(options) {}

HttpReply LiveRoutes::status(const HttpRequest&) {
  MapFacts facts = map_.read([](const RadarMap& m) {
    MapFacts f;
    f.resolution_m = m.tree().getResolution();
    f.nodes = m.tree().size();
    f.updates = m.n_updates();
    f.rejected = m.n_rejected();
    return f;
  });
  facts.version = map_.version();
  facts.last_snapshot_ms = map_.last_snapshot_ms();
  facts.snapshots = map_.snapshot_counts();
  facts.bodies_made = exports_.made();
  facts.bodies_reused = exports_.reused();
  return json_reply(200, live_status_json(mapper_.source().describe(), mapper_.status(), saver_.status(), facts));
}

HttpReply LiveRoutes::map_file(const HttpRequest&, MapFile file) {
  const MapSnapshot snap = map_.shared_snapshot();
  const auto body = exports_.body(snap, file, [&](const RadarMap& m) {
    switch (file) {
      case MapFile::Bt:
        return bt_bytes(m.tree());
      case MapFile::Ot:
        return ot_bytes(m.tree());
      case MapFile::Pcd:
        return pcd_bytes(m);
      case MapFile::SlicePgm:
      case MapFile::SliceYaml:
        break;
    }
    const SliceGrid grid = make_slice(m.tree(), options_.slice_z_min_m, options_.slice_z_max_m);
    if (file == MapFile::SlicePgm) return slice_pgm_bytes(grid);
    return slice_yaml_text(grid, "slice.pgm", options_);
  });
  const char* type = file == MapFile::SlicePgm    ? "image/x-portable-graymap"
                     : file == MapFile::SliceYaml ? "application/yaml"
                                                  : "application/octet-stream";
  HttpReply reply = bytes_reply(*body, type);
  reply.headers["X-Map-Version"] = std::to_string(snap.version);
  return reply;
}

HttpReply LiveRoutes::occupancy(const HttpRequest& r) {
  const Vec3 p(number_param(r, "x"), number_param(r, "y"), number_param(r, "z"));
  return map_.read([&](const RadarMap& m) {
    const octomap::OcTree& tree = m.tree();
    octomap::OcTreeKey key;
    if (!tree.coordToKeyChecked(p.x(), p.y(), p.z(), key)) throw HttpError(400, "point lies outside the map's range");
    nlohmann::json j = {{"x", p.x()},
                        {"y", p.y()},
                        {"z", p.z()},
                        {"voxel_center", {tree.keyToCoord(key[0]), tree.keyToCoord(key[1]), tree.keyToCoord(key[2])}}};
    const octomap::OcTreeNode* node = tree.search(key);
    if (!node) {
      j["state"] = "unknown";
      j["probability"] = nullptr;
      j["log_odds"] = nullptr;
    } else {
      j["state"] = tree.isNodeOccupied(node) ? "occupied" : "free";
      j["probability"] = node->getOccupancy();
      j["log_odds"] = node->getLogOdds();
      j["intensity"] = m.intensity_at(key);
    }
    return json_reply(200, j);
  });
}

HttpReply LiveRoutes::save(const HttpRequest& r) {
  const nlohmann::json body = body_object(r, {"prefix"});
  std::string prefix = saver_.default_prefix();
  if (body.contains("prefix")) {
    if (!body["prefix"].is_string()) throw HttpError(400, "'prefix' must be a string");
    try {
      prefix = saver_.confined_prefix(body["prefix"].get<std::string>());
    } catch (const SaveNameError& e) {
      throw HttpError(400, e.what());
    }
  }
  SaveResult s;
  try {
    s = saver_.save(prefix);
  } catch (const ExportError& e) {
    throw HttpError(500, e.what());
  }
  nlohmann::json files = nlohmann::json::array();
  for (const char* suffix : {".bt", ".ot", ".pcd", "_slice.pgm", "_slice.yaml", "_report.json"})
    files.push_back(prefix + suffix);
  return json_reply(200, {{"prefix", prefix},
                          {"files", files},
                          {"save_id", s.save_id},
                          {"map_version", s.map_version},
                          {"snapshot_ms", s.snapshot_ms},
                          {"total_ms", s.total_ms}});
}

HttpReply LiveRoutes::reset(const HttpRequest& r) {
  body_object(r, {});
  map_.write([](RadarMap& m) { m.clear(); });
  return json_reply(200, {{"reset", true}});
}

HttpReply LiveRoutes::clear_bbox(const HttpRequest& r) {
  const nlohmann::json body = body_object(r, {"min", "max"});
  const Vec3 lo = point_of(body, "min"), hi = point_of(body, "max");
  if ((lo.array() > hi.array()).any()) throw HttpError(400, "'min' must be <= 'max' on every axis");
  const std::size_t n = map_.write([&](RadarMap& m) { return m.clear_box(lo, hi); });
  return json_reply(200, {{"cleared_voxels", n}});
}

}  // namespace omni
