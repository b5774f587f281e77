#pragma once
// The handlers behind the live HTTP API (octo_server/live/http.hpp), free of the HTTP library: each takes the
// request's query parameters and body and returns the reply, or throws HttpError (4xx).

#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "export_cache.hpp"
#include "octo_server/live/http_access.hpp"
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

// A bad request; what() is the reason sent back as {"error": ...}.
class HttpError : public std::runtime_error {
 public:
  HttpError(int status, const std::string& reason) : std::runtime_error(reason), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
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

  // The connection facts GET /status shows under "http" (none until set).
  void set_http_facts(std::function<nlohmann::json()> facts) { http_facts_ = std::move(facts); }

 private:
  std::function<nlohmann::json()> http_facts_;
  LiveMapper& mapper_;
  LiveMap& map_;
  MapSaver& saver_;
  MapOptions options_;
  ExportCache exports_;
};

// One route of the API: its method and path, whether it changes the map or writes files (and so
// needs the token beyond loopback), and its handler.
struct LiveRoute {
  const char* method;  // "GET" or "POST"
  const char* path;
  RouteAccess access;
  std::function<HttpReply(LiveRoutes&, const HttpRequest&)> handle;
};

// Every route of the live API: the one place saying which are read-only and which mutate. A new
// route goes here (octo_server/live/http.cpp registers them all).
const std::vector<LiveRoute>& live_route_table();
// The route of the table for method and path, or nullptr.
const LiveRoute* find_live_route(std::string_view method, std::string_view path);

}  // namespace omni
