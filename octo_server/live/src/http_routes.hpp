#pragma once
// The handlers behind the live HTTP API (octo_server/live/http.hpp), free of the HTTP library: each takes the
// request's query parameters and body and returns the reply, or throws HttpError (4xx).

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "export_cache.hpp"
#include "octo_server/live/event_hub.hpp"
#include "octo_server/live/http_access.hpp"
#include "octo_server/live/http_parse.hpp"
#include "octo_server/live/map.hpp"
#include "octo_server/live/mapper.hpp"
#include "octo_server/live/saver.hpp"

namespace omni {

struct HttpRequest {
  std::multimap<std::string, std::string> params;
  std::string body;
};

struct HttpReply {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::map<std::string, std::string> headers;  // besides Content-Type
};

HttpReply json_reply(int status, const nlohmann::json& body);

class LiveRoutes {
 public:
  LiveRoutes(LiveMapper& mapper, LiveMap& map, MapSaver& saver, const MapOptions& options);

  HttpReply status(const HttpRequest& r);
  // The file made from the map's shared snapshot (octo_server/live/map.hpp), serialized once per map version;
  // header X-Map-Version names the version.
  HttpReply map_file(const HttpRequest& r, MapFile file);
  // ?x=&y=&z= (metres, world frame): the voxel holding that point.
  HttpReply occupancy(const HttpRequest& r);
  // Body empty or {"prefix": NAME}.
  HttpReply save(const HttpRequest& r);
  HttpReply reset(const HttpRequest& r);
  // Body {"min": [x, y, z], "max": [x, y, z]}.
  HttpReply clear_bbox(const HttpRequest& r);

  // The viewer page (octo_server/viewer/page.hpp), made once.
  HttpReply page(const HttpRequest& r);
  // The slice as a greyscale PNG; headers X-Map-Version, X-Slice-Origin-X-M, X-Slice-Origin-Y-M
  // (world xy of the image's lower-left corner) and X-Slice-Resolution-M. Made once per map version.
  HttpReply slice_png(const HttpRequest& r);
  // The occupied voxels (octo_server/viewer/map_views.hpp: x, y, z, intensity as little-endian
  // float32 each); headers X-Map-Version, X-Voxel-Size-M, X-Voxel-Count. Made once per map version.
  HttpReply voxels(const HttpRequest& r);
  // The robot's path (PosePath::to_json).
  HttpReply path(const HttpRequest& r);
  // The status body (GET /status) as JSON, for the event stream too.
  nlohmann::json status_json();
  unsigned long map_version() const { return map_.version(); }
  // The server-sent event clients of GET /events.
  EventHub& events() { return events_; }
  // The connection facts GET /status shows under "http" (none until set).
  void set_http_facts(std::function<nlohmann::json()> facts) { http_facts_ = std::move(facts); }

 private:
  std::function<nlohmann::json()> http_facts_;
  LiveMapper& mapper_;
  LiveMap& map_;
  MapSaver& saver_;
  MapOptions options_;
  ExportCache exports_;
  // A viewer body with its headers, made once per map version.
  struct ViewBody {
    std::mutex mutex;
    std::shared_ptr<const HttpReply> reply;
    unsigned long version = 0;
  };
  std::shared_ptr<const HttpReply> view_body(ViewBody& cache, const std::function<HttpReply(const MapSnapshot&)>& make);
  ViewBody slice_png_, voxels_;
  EventHub events_;
};

// One route of the API: its method and path, whether it changes the map or writes files (and so
// needs the token beyond loopback), and its handler.
struct LiveRoute {
  const char* method;  // "GET" or "POST"
  const char* path;
  RouteAccess access;
  std::function<HttpReply(LiveRoutes&, const HttpRequest&)> handle;  // empty for a stream
};

// Every route of the live API: the one place saying which are read-only and which mutate. A new
// route goes here (octo_server/live/http.cpp registers them all).
const std::vector<LiveRoute>& live_route_table();
// The route of the table for method and path, or nullptr.
const LiveRoute* find_live_route(std::string_view method, std::string_view path);

}  // namespace omni
