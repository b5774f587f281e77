#include "http_routes.hpp"

#include "octo_server/export/atomic_file.hpp"
#include "octo_server/export/exports.hpp"
#include "octo_server/live/status.hpp"
#include "octo_server/map/slice.hpp"
#include "octo_server/viewer/map_views.hpp"
#include "octo_server/viewer/page.hpp"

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
  return json_reply(200, status_json());
}

nlohmann::json LiveRoutes::status_json() {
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
  nlohmann::json j = live_status_json(mapper_.source().describe(), mapper_.status(), saver_.status(), facts);
  j["events"] = events_.stats();
  if (http_facts_) j["http"] = http_facts_();
  return j;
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
  if (s.page) files.push_back(prefix + ".html");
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
  mapper_.clear_path();
  return json_reply(200, {{"reset", true}});
}

HttpReply LiveRoutes::clear_bbox(const HttpRequest& r) {
  const nlohmann::json body = body_object(r, {"min", "max"});
  const Vec3 lo = point_of(body, "min"), hi = point_of(body, "max");
  if ((lo.array() > hi.array()).any()) throw HttpError(400, "'min' must be <= 'max' on every axis");
  const std::size_t n = map_.write([&](RadarMap& m) { return m.clear_box(lo, hi); });
  return json_reply(200, {{"cleared_voxels", n}});
}

HttpReply LiveRoutes::page(const HttpRequest&) {
  static const std::string kPage = viewer_page(nullptr);
  HttpReply reply{200, "text/html; charset=utf-8", kPage, {}};
  reply.headers["Cache-Control"] = "no-cache";
  return reply;
}

std::shared_ptr<const HttpReply> LiveRoutes::view_body(ViewBody& cache,
                                                       const std::function<HttpReply(const MapSnapshot&)>& make) {
  const MapSnapshot snap = map_.shared_snapshot();
  std::lock_guard lock(cache.mutex);
  if (!cache.reply || cache.version != snap.version) {
    HttpReply reply = make(snap);
    reply.headers["X-Map-Version"] = std::to_string(snap.version);
    reply.headers["Cache-Control"] = "no-store";
    cache.reply = std::make_shared<const HttpReply>(std::move(reply));
    cache.version = snap.version;
  }
  return cache.reply;
}

HttpReply LiveRoutes::slice_png(const HttpRequest&) {
  return *view_body(slice_png_, [&](const MapSnapshot& snap) {
    const SliceGrid grid = make_slice(snap.map->tree(), options_.slice_z_min_m, options_.slice_z_max_m);
    HttpReply reply = bytes_reply(slice_png_bytes(grid), "image/png");
    reply.headers["X-Slice-Origin-X-M"] = nlohmann::json(grid.origin_x_m).dump();
    reply.headers["X-Slice-Origin-Y-M"] = nlohmann::json(grid.origin_y_m).dump();
    reply.headers["X-Slice-Resolution-M"] = nlohmann::json(grid.resolution_m).dump();
    return reply;
  });
}

HttpReply LiveRoutes::voxels(const HttpRequest&) {
  return *view_body(voxels_, [&](const MapSnapshot& snap) {
    HttpReply reply = bytes_reply(voxel_bytes(*snap.map), "application/octet-stream");
    reply.headers["X-Voxel-Size-M"] = nlohmann::json(snap.map->tree().getResolution()).dump();
    reply.headers["X-Voxel-Count"] = std::to_string(reply.body.size() / (kVoxelFloats * sizeof(float)));
    reply.headers["X-Voxel-Fields"] = "x_m y_m z_m intensity (float32 little-endian)";
    return reply;
  });
}

HttpReply LiveRoutes::path(const HttpRequest&) {
  HttpReply reply = json_reply(200, mapper_.path().to_json());
  reply.headers["Cache-Control"] = "no-store";
  return reply;
}

const std::vector<LiveRoute>& live_route_table() {
  using A = RouteAccess;
  static const std::vector<LiveRoute> table = {
      {"GET", "/status", A::ReadOnly, [](LiveRoutes& l, const HttpRequest& r) { return l.status(r); }},
      {"GET", "/map.bt", A::ReadOnly, [](LiveRoutes& l, const HttpRequest& r) { return l.map_file(r, MapFile::Bt); }},
      {"GET", "/map.ot", A::ReadOnly, [](LiveRoutes& l, const HttpRequest& r) { return l.map_file(r, MapFile::Ot); }},
      {"GET", "/map.pcd", A::ReadOnly, [](LiveRoutes& l, const HttpRequest& r) { return l.map_file(r, MapFile::Pcd); }},
      {"GET", "/slice.pgm", A::ReadOnly,
       [](LiveRoutes& l, const HttpRequest& r) { return l.map_file(r, MapFile::SlicePgm); }},
      {"GET", "/slice.yaml", A::ReadOnly,
       [](LiveRoutes& l, const HttpRequest& r) { return l.map_file(r, MapFile::SliceYaml); }},
      {"GET", "/occupancy", A::ReadOnly, [](LiveRoutes& l, const HttpRequest& r) { return l.occupancy(r); }},
      {"GET", "/", A::Public, [](LiveRoutes& l, const HttpRequest& r) { return l.page(r); }},
      {"GET", "/slice.png", A::ReadOnly, [](LiveRoutes& l, const HttpRequest& r) { return l.slice_png(r); }},
      {"GET", "/voxels.bin", A::ReadOnly, [](LiveRoutes& l, const HttpRequest& r) { return l.voxels(r); }},
      {"GET", "/path.json", A::ReadOnly, [](LiveRoutes& l, const HttpRequest& r) { return l.path(r); }},
      // The event stream is served by the server itself (a chunked reply), not by a handler here.
      {"GET", "/events", A::ReadOnly, nullptr},
      {"POST", "/save", A::Mutating, [](LiveRoutes& l, const HttpRequest& r) { return l.save(r); }},
      {"POST", "/reset", A::Mutating, [](LiveRoutes& l, const HttpRequest& r) { return l.reset(r); }},
      {"POST", "/clear_bbox", A::Mutating, [](LiveRoutes& l, const HttpRequest& r) { return l.clear_bbox(r); }},
  };
  return table;
}

const LiveRoute* find_live_route(std::string_view method, std::string_view path) {
  for (const LiveRoute& r : live_route_table())
    if (method == r.method && path == r.path) return &r;
  return nullptr;
}

}  // namespace omni
