#pragma once
// The handlers behind the live HTTP API (octo_server/live/http.hpp), free of the HTTP library: each takes the
// request's query parameters and body and returns the reply, or throws HttpError (4xx).

#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "export_cache.hpp"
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

 private:
  LiveMapper& mapper_;
  LiveMap& map_;
  MapSaver& saver_;
  MapOptions options_;
  ExportCache exports_;
};

}  // namespace omni
