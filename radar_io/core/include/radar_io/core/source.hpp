#pragma once
// A stream of frames (sweeps with poses). Sources live at the I/O edge: simulator, bags, USB, TCP.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "radar_io/core/ground_truth.hpp"
#include "radar_io/core/occupancy_grid.hpp"
#include "radar_io/core/record_sink.hpp"
#include "radar_io/core/types.hpp"

namespace omni {

class Source {
 public:
  virtual ~Source() = default;
  // Next frame in time order; std::nullopt when the stream has ended.
  virtual std::optional<Frame> next() = 0;
  // Fraction of the stream consumed in [0, 1], or a negative value when unknown (live sources).
  virtual double progress() const { return -1.0; }
  // Seconds of data the stream covers so far (stamp of the last frame minus the first).
  virtual double data_seconds() const = 0;
  // Ground truth of the scene, when the source knows it (simulator); nullptr otherwise.
  virtual const GroundTruth* truth() const { return nullptr; }
  // Human-readable description, e.g. "sim:config/scenes/side_cans.yaml".
  virtual std::string describe() const = 0;
  // A map of the same world from another sensor (a bag's lidar /map), when the source has one.
  virtual const OccupancyGrid* reference_map() const { return nullptr; }
  // Named counts of what the source read, skipped and rejected so far, for the run report.
  virtual std::vector<std::pair<std::string, double>> counters() const { return {}; }
  // Problems met so far that did not stop the stream (a truncated bag, skipped messages), as
  // sentences for the log and the report.
  virtual std::vector<std::string> warnings() const { return {}; }
  // Hands the raw radar messages and poses to `sink` (not owned; nullptr detaches) from now on,
  // for recording; false when this source has no raw messages to give (nothing is recorded).
  virtual bool attach_recorder(RecordSink* /*sink*/) { return false; }
};

}  // namespace omni
