#pragma once
// The live server's HTTP API (cpp-httplib), octomap_server's services over HTTP:
//   GET  /status                      counters, rates, queue, latency, link, map, saves (JSON)
//   GET  /map.bt /map.ot /map.pcd     the map as the files of a save
//   GET  /slice.pgm /slice.yaml       the 2D slice (the YAML names image slice.pgm)
//   GET  /occupancy?x=&y=&z=          one voxel (JSON)
//   POST /save      [{"prefix": NAME}]            save every output (NAME inside the map folder)
//   POST /reset                                   forget the map
//   POST /clear_bbox {"min": [x,y,z], "max": [x,y,z]}  clear a box to free
// Bad requests get a 4xx status and {"error": REASON}; request bodies over the limit get 413.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "octo_server/live/mapper.hpp"
#include "octo_server/live/saver.hpp"

namespace omni {

inline constexpr std::size_t kHttpMaxBodyBytes = 64 * 1024;

class LiveHttpServer {
 public:
  // Serves `map` while `mapper` maps into it; `saver` writes the saves. Not owned.
  LiveHttpServer(LiveMapper& mapper, LiveMap& map, MapSaver& saver, const MapOptions& options);
  // stop().
  ~LiveHttpServer();
  LiveHttpServer(const LiveHttpServer&) = delete;
  LiveHttpServer& operator=(const LiveHttpServer&) = delete;

  // Binds host:port (port 0: any free port) and returns the bound port. Throws
  // std::runtime_error naming the address when it cannot be bound.
  std::uint16_t bind(const std::string& host, std::uint16_t port);
  // Serves requests on a thread of its own (after bind()).
  void start();
  // Stops serving and joins the thread. Idempotent.
  void stop();

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace omni
