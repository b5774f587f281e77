#include "octo_server/live/saver.hpp"

#include <chrono>

#include "octo_server/export/atomic_file.hpp"
#include "octo_server/export/exports.hpp"

namespace omni {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

bool allowed_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
}

}  // namespace

MapSaver::MapSaver(const AppConfig& config, LiveMap& map, ReportFn report)
    : map_(map), options_(config.map), report_(std::move(report)), default_prefix_(config.out_prefix) {
  folder_ = fs::path(default_prefix_).parent_path();
  if (folder_.empty()) folder_ = ".";
}

MapSaver::~MapSaver() {
  stop_autosave();
}

SaveResult MapSaver::save(const std::string& prefix) {
  std::lock_guard save_lock(save_mutex_);
  const auto t0 = Clock::now();
  SaveResult r;
  r.prefix = prefix;
  try {
    const MapSnapshot snap = map_.shared_snapshot();
    r.snapshot_ms = snap.copy_ms;
    r.map_version = snap.version;
    const SliceGrid slice = make_slice(snap.map->tree(), options_.slice_z_min_m, options_.slice_z_max_m);
    const nlohmann::json report = report_(*snap.map, slice);
    r.save_id = export_all(*snap.map, slice, options_, prefix, report, snap.version).id;
    if (page_) {
      page_(*snap.map, slice, report, prefix + ".html");
      r.page = true;
    }
    r.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    std::lock_guard lock(mutex_);
    ++status_.saves;
    status_.last_prefix = prefix;
    last_ok_ = Clock::now();
    if (prefix == default_prefix_) saved_version_ = snap.version;
  } catch (const std::exception& e) {
    std::lock_guard lock(mutex_);
    ++status_.failures;
    status_.last_error = e.what();
    throw;
  }
  return r;
}

std::string MapSaver::confined_prefix(const std::string& name) const {
  if (name.empty()) throw SaveNameError("prefix is empty");
  constexpr std::size_t kMaxName = 200;  // leaves room for the longest suffix in a 255-byte file name
  if (name.size() > kMaxName)
    throw SaveNameError("prefix is " + std::to_string(name.size()) + " characters long; at most " +
                        std::to_string(kMaxName));
  if (name.front() == '/') throw SaveNameError("prefix '" + name + "' is absolute; give a name inside the map folder");
  std::size_t start = 0;
  while (start <= name.size()) {
    const std::size_t slash = std::min(name.find('/', start), name.size());
    const std::string part = name.substr(start, slash - start);
    if (part.empty()) throw SaveNameError("prefix '" + name + "' has an empty path part");
    if (part == "." || part == "..")
      throw SaveNameError("prefix '" + name + "' has a '" + part + "' part; it must stay inside the map folder");
    for (const char c : part)
      if (!allowed_char(c)) throw SaveNameError("prefix '" + name + "' has a character other than A-Z a-z 0-9 . _ - /");
    start = slash + 1;
  }
  const fs::path target = folder_ / name;
  std::error_code ec;
  const fs::path dir = fs::canonical(target.parent_path(), ec);
  if (ec) throw SaveNameError("folder of '" + name + "' does not exist in the map folder " + folder_.string());
  const fs::path root = fs::canonical(folder_, ec);
  if (ec) throw SaveNameError("the map folder " + folder_.string() + " does not exist");
  const auto [end, _] = std::mismatch(root.begin(), root.end(), dir.begin(), dir.end());
  if (end != root.end())
    throw SaveNameError("prefix '" + name + "' resolves outside the map folder " + folder_.string());
  return target.string();
}

void MapSaver::start_autosave(double interval_s) {
  if (!(interval_s > 0.0) || autosaver_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    saved_version_ = map_.version();  // nothing to save until the map changes
    stop_autosave_ = false;
  }
  autosaver_ = std::thread([this, interval_s] { autosave_loop(interval_s); });
}

void MapSaver::stop_autosave() {
  {
    std::lock_guard lock(mutex_);
    stop_autosave_ = true;
  }
  wake_.notify_all();
  if (autosaver_.joinable()) autosaver_.join();
}

void MapSaver::autosave_loop(double interval_s) {
  std::unique_lock lock(mutex_);
  while (!wake_.wait_for(lock, std::chrono::duration<double>(interval_s), [&] { return stop_autosave_; })) {
    if (map_.version() == saved_version_) continue;
    lock.unlock();
    bool ok = true;
    try {
      save(default_prefix_);
    } catch (const std::exception&) {
      ok = false;  // counted by save()
    }
    lock.lock();
    if (ok) ++status_.autosaves;
  }
}

SaverStatus MapSaver::status() const {
  std::lock_guard lock(mutex_);
  SaverStatus s = status_;
  if (s.saves > 0) s.last_save_age_s = std::chrono::duration<double>(Clock::now() - last_ok_).count();
  return s;
}

int final_save(MapSaver& saver, const std::function<void(const std::string&)>& info,
               const std::function<void(const std::string&)>& warn) {
  try {
    const SaveResult s = saver.save(saver.default_prefix());
    if (info) info("saved " + s.prefix + ".bt .ot .pcd _slice.pgm _slice.yaml _report.json" + (s.page ? " .html" : ""));
    return 0;
  } catch (const std::exception& e) {
    if (warn) warn(std::string("final save failed: ") + e.what());
    return 1;
  }
}

}  // namespace omni
