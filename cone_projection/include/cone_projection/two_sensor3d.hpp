#pragma once
// Two radars on one body (thesis 3.5, docs/frames-and-signs.md#circle-geometry): a static target seen by both lies on
// both detections' reprojection circles; associated detections are intersected into points.

#include <cstddef>
#include <optional>
#include <vector>

#include "cone_projection/circle_meeting.hpp"
#include "cone_projection/options.hpp"
#include "cone_projection/sample_split.hpp"
#include "doppler/range_line.hpp"

namespace omni {

// Optional direction-of-arrival angles of one detection in its sensor's frame (radians; the
// frame of q_world_radar, which already holds an inverted mount's roll).
struct DoaObservation {
  std::optional<double> azimuth_rad;
  std::optional<double> elevation_rad;
};

enum class TwoSensorReject {
  None,
  NoIntersection,  // the circles stay further apart than two_sensor_gap_m
  OutsideFov,      // every candidate lies outside one of the two fields of view
  BelowGround,     // every candidate left lies below ground_z_m
  DoaMismatch,     // no candidate left agrees with the measured DOA angles
};

struct TwoSensorResult {
  std::vector<WeightedPoint> points;  // 1 point of weight 1, or 2 mirror points of weight 0.5
  TwoSensorReject reject = TwoSensorReject::None;
  double gap_m = 0.0;  // smallest distance between the two circles
  bool ambiguous() const { return points.size() > 1; }
};

// Intersects the reprojection circles of one detection of each sensor (each with its own pose,
// possibly at different stamps: the target is static) with meet_circles and
// options.two_sensor_gap_m, then drops candidates that lie outside either sensor's field of
// view, below the ground (options.ground_constraint), or further than options.doa_tolerance_deg
// from a given DOA angle. What survives shares the weight equally.
TwoSensorResult intersect_two_sensors(const Detection& a, const Detection& b, const ProjectionOptions& options,
                                      const DoaObservation& doa_a = {}, const DoaObservation& doa_b = {});

// A detection of sensor a paired with one of sensor b.
struct SensorPairing {
  std::size_t index_a = 0, index_b = 0;
  double gap_m = 0.0;  // distance between their circles
};

// One-to-one pairs whose circles come within gap_tolerance_m, chosen greedily by smallest gap
// (every detection in at most one pair), sorted by gap. Pairs are gated first on the spheres
// (centre distance <= radii + tolerance) and, for parallel circles, on the along-track
// difference; the gap itself is meet_circles's.
std::vector<SensorPairing> associate_two_sensors(const std::vector<Detection>& a, const std::vector<Detection>& b,
                                                 double gap_tolerance_m);

}  // namespace omni
