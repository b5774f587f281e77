#pragma once
// The bodies of GET /map.bt, /map.ot, /map.pcd, /slice.pgm and /slice.yaml, serialized once per
// map version and shared by every request of that version.

#include <array>
#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "octo_server/live/map.hpp"

namespace omni {

enum class MapFile { Bt, Ot, Pcd, SlicePgm, SliceYaml };
inline constexpr std::size_t kMapFileKinds = 5;

class ExportCache {
 public:
  using Make = std::function<std::string(const RadarMap&)>;

  // The body of `file` for `snapshot`: the cached body when it was made at snapshot.version,
  // otherwise make(*snapshot.map), which then replaces it. Concurrent requests for one file wait
  // for the one serialization. Thread-safe; exceptions from make propagate and cache nothing.
  std::shared_ptr<const std::string> body(const MapSnapshot& snapshot, MapFile file, const Make& make);

  // Bodies serialized, and bodies handed out again, so far.
  long made() const { return made_.load(); }
  long reused() const { return reused_.load(); }

 private:
  struct Entry {
    std::mutex mutex;
    std::shared_ptr<const std::string> bytes;  // null until made
    unsigned long version = 0;
  };
  std::array<Entry, kMapFileKinds> entries_;
  std::atomic<long> made_{0};
  std::atomic<long> reused_{0};
};

}  // namespace omni
