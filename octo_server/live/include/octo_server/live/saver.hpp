#pragma once
// Saving the live map: every output of a prefix (PREFIX.bt .ot .pcd _slice.pgm/.yaml
// _report.json) from the map's shared snapshot, as one all-or-nothing save (export_all), then
// PREFIX.html from the same snapshot when a page writer is set (octo_server/live/live_page.hpp);
// periodic autosaves while the map changes; and the confinement of names asked for over HTTP to
// the map folder.

#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "octo_server/config/app_config.hpp"
#include "octo_server/live/map.hpp"
#include "octo_server/map/slice.hpp"

namespace omni {

// A save name that would leave the map folder or is malformed; what() says why (HTTP 400).
class SaveNameError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct SaveResult {
  std::string prefix;
  std::string save_id;            // the report's save.id
  unsigned long map_version = 0;  // LiveMap version saved
  double snapshot_ms = 0.0;       // shared lock held to copy the map; 0 when a snapshot was reused
  double total_ms = 0.0;          // copy, slice, report and writing every file
  bool page = false;              // PREFIX.html was written too
};

struct SaverStatus {
  long saves = 0;  // successful saves (autosaves included)
  long autosaves = 0;
  long failures = 0;
  std::string last_prefix;
  double last_save_age_s = -1.0;  // seconds since the latest successful save; -1 before one
  std::string last_error;
};

class MapSaver {
 public:
  // The report written with a save, from the snapshot being saved and its slice.
  using ReportFn = std::function<nlohmann::json(const RadarMap& snapshot, const SliceGrid& slice)>;
  // Writes the viewer page of a save to html_path atomically from the snapshot saved, its slice and
  // its report; throws (ExportError naming the file) when it cannot.
  using PageFn = std::function<void(const RadarMap& snapshot, const SliceGrid& slice, const nlohmann::json& report,
                                    const std::string& html_path)>;

  // Saves go to config.out_prefix by default; named saves to the folder holding it.
  MapSaver(const AppConfig& config, LiveMap& map, ReportFn report);
  // Stops the autosave thread.
  ~MapSaver();
  MapSaver(const MapSaver&) = delete;
  MapSaver& operator=(const MapSaver&) = delete;

  // Saves the shared snapshot under `prefix` (one save at a time): all seven files or, on a
  // failure, none (the previous save stays as it was); then PREFIX.html when a page writer is set
  // (a view for people outside the all-or-nothing set: when it fails the map files stay written and
  // the save counts as failed). Throws ExportError naming the file that could not be written, or
  // std::invalid_argument (bad slice thresholds).
  SaveResult save(const std::string& prefix);
  // Every later save also writes PREFIX.html with `page` (null: no page). Call before saves start.
  void set_page(PageFn page) { page_ = std::move(page); }
  // The default prefix (output.prefix).
  const std::string& default_prefix() const { return default_prefix_; }

  // The prefix for a name asked for over HTTP: FOLDER/NAME where FOLDER holds output.prefix.
  // NAME must be relative, made of [A-Za-z0-9._-] parts separated by '/', without "." or ".."
  // parts, and its folder must exist inside FOLDER (also after resolving symbolic links).
  // Throws SaveNameError saying what is wrong.
  std::string confined_prefix(const std::string& name) const;

  // Saves to the default prefix every interval_s seconds when the map changed since the last
  // save (interval_s <= 0: never). Failures are counted, never thrown.
  void start_autosave(double interval_s);
  void stop_autosave();

  SaverStatus status() const;

 private:
  void autosave_loop(double interval_s);

  LiveMap& map_;
  MapOptions options_;
  ReportFn report_;
  PageFn page_;
  std::string default_prefix_;
  std::filesystem::path folder_;
  std::mutex save_mutex_;     // one save at a time
  mutable std::mutex mutex_;  // guards status_, last_ok_, stop_autosave_
  std::condition_variable wake_;
  SaverStatus status_;
  std::chrono::steady_clock::time_point last_ok_;
  unsigned long saved_version_ = ~0ul;
  bool stop_autosave_ = false;
  std::thread autosaver_;
};

// A run's last save, to saver.default_prefix(): says where it went through `info`, or why it failed
// through `warn` (either may be empty). Returns 0 when saved, 1 when not.
int final_save(MapSaver& saver, const std::function<void(const std::string&)>& info,
               const std::function<void(const std::string&)>& warn);

}  // namespace omni
