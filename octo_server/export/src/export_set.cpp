// export_all: the seven outputs of a prefix as one all-or-nothing save with a manifest.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <span>

#include <zlib.h>  // crc32_z: the CRC-32 of each saved file

#include "octo_server/export/atomic_file.hpp"
#include "octo_server/export/atomic_file_set.hpp"
#include "octo_server/export/exports.hpp"
#include "octo_server/export/hit_views_file.hpp"

namespace omni {
namespace fs = std::filesystem;

nlohmann::json SaveManifest::to_json() const {
  nlohmann::json files = nlohmann::json::array();
  for (const SavedFile& f : this->files) files.push_back({{"name", f.name}, {"bytes", f.bytes}, {"crc32", f.crc32}});
  return {{"id", id}, {"map_version", map_version ? nlohmann::json(*map_version) : nlohmann::json()}, {"files", files}};
}

std::string new_save_id() {
  static std::atomic<unsigned long> counter{0};
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm utc{};
  gmtime_r(&t, &utc);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d%02d%02dT%02d%02d%02d.%03dZ-%ld-%lu", utc.tm_year + 1900, utc.tm_mon + 1,
                utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec, static_cast<int>(ms), static_cast<long>(::getpid()),
                counter.fetch_add(1) + 1);
  return buf;
}

SaveManifest export_all(const RadarMap& map, const SliceGrid& grid, const MapOptions& options,
                        const std::string& prefix, const nlohmann::json& report,
                        std::optional<unsigned long> map_version) {
  check_slice_thresholds(options);
  check_slice_grid(grid);
  if (!report.is_null() && !report.is_object())
    throw std::invalid_argument("export_all: the report must be a JSON object");
  const fs::path first = prefix + ".bt";
  try {
    require_writable_directory(first.parent_path());
  } catch (const ExportError& e) {
    throw ExportError("cannot write outputs for prefix '" + prefix + "': " + e.what());
  }
  SaveManifest manifest{new_save_id(), map_version, {}};
  AtomicFileSet set;
  // Each body is made, written to its temporary file and freed before the next one.
  const auto stage = [&](const std::string& suffix, const std::string& bytes) {
    const fs::path path = prefix + suffix;
    set.write(path, bytes);
    const auto crc = ::crc32_z(0L, reinterpret_cast<const Bytef*>(bytes.data()), bytes.size());
    manifest.files.push_back({path.filename().string(), bytes.size(), static_cast<std::uint32_t>(crc)});
  };
  stage(".bt", bt_bytes(map.tree()));
  stage(".ot", ot_bytes(map.tree()));
  stage(".pcd", pcd_bytes(map));
  stage("_views.bin", hit_views_bytes(map));
  const std::string pgm_suffix = "_slice.pgm";
  stage(pgm_suffix, slice_pgm_bytes(grid));
  stage("_slice.yaml", slice_yaml_text(grid, fs::path(prefix + pgm_suffix).filename().string(), options));
  nlohmann::json full = report.is_null() ? nlohmann::json::object() : report;
  full["save"] = manifest.to_json();
  set.write(prefix + "_report.json", full.dump(2) + "\n");
  set.commit();
  return manifest;
}

}  // namespace omni
