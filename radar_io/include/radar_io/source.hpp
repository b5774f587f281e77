#pragma once
// A stream of frames (sweeps with poses). Sources live at the I/O edge: simulator, bags, USB, TCP.

#include <optional>
#include <string>

#include "radar_io/ground_truth.hpp"
#include "radar_io/types.hpp"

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
};

}  // namespace omni
