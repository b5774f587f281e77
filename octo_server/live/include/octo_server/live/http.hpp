#pragma once
// The live server's HTTP API (cpp-httplib), octomap_server's services over HTTP:
//   GET  /status                      counters, rates, queue, latency, link, map, saves, http (JSON)
//   GET  /map.bt /map.ot /map.pcd     the map as the files of a save
//   GET  /slice.pgm /slice.yaml       the 2D slice (the YAML names image slice.pgm)
//   GET  /occupancy?x=&y=&z=          one voxel (JSON)
//   POST /save      [{"prefix": NAME}]            save every output (NAME inside the map folder)
//   POST /reset                                   forget the map
//   POST /clear_bbox {"min": [x,y,z], "max": [x,y,z]}  clear a box to free
// Bad requests get a 4xx status and {"error": REASON}; request bodies over the limit get 413.
// Beyond loopback the POST routes need the token (octo_server/live/http_access.hpp): 401 without
// it; cross-origin requests not allowed by http.cors_origin get 403. A request whose line,
// headers and body do not arrive within http.read_timeout_s gets 408 (or the connection closes);
// connections beyond http.max_connections get 503.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "octo_server/live/http_options.hpp"
#include "octo_server/live/mapper.hpp"
#include "octo_server/live/saver.hpp"

namespace omni {

inline constexpr std::size_t kHttpMaxBodyBytes = 64 * 1024;

// Connection counts since start (GET /status "http").
struct HttpConnectionCounts {
  long accepted = 0;   // served (not refused)
  long refused = 0;    // answered 503 (over http.max_connections)
  long timed_out = 0;  // closed because a request did not arrive within http.read_timeout_s
  int active = 0;      // being served now
  int peak = 0;        // most served at once
};

class LiveHttpServer {
 public:
  // Serves `map` while `mapper` maps into it; `saver` writes the saves. Not owned.
  LiveHttpServer(LiveMapper& mapper, LiveMap& map, MapSaver& saver, const MapOptions& options,
                 const HttpOptions& http = {});
  // stop().
  ~LiveHttpServer();
  LiveHttpServer(const LiveHttpServer&) = delete;
  LiveHttpServer& operator=(const LiveHttpServer&) = delete;

  // Binds host:port (port 0: any free port) and returns the bound port; decides whether a token
  // is required (beyond loopback, or http.token set) and generates it when none is configured.
  // Throws std::runtime_error naming the address when it cannot be bound.
  std::uint16_t bind(const std::string& host, std::uint16_t port);
  // Serves requests on a thread of its own (after bind()).
  void start();
  // Stops serving and joins the thread. Idempotent.
  void stop();

  // The token the server requires ("" when none; valid after bind()), and whether it was generated.
  const std::string& token() const;
  bool token_generated() const;
  HttpConnectionCounts connection_counts() const;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace omni
