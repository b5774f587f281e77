#pragma once
// The robot's path: straight segments, circular arcs and turns on the spot driven one after the
// other at constant speeds. Poses are evaluated analytically (no integration drift).

#include <vector>

#include "radar_io/pose2.hpp"

namespace omni {

struct TrajectorySegment {
  enum class Kind { Straight, Arc, Turn };
  Kind kind = Kind::Straight;
  double length_m = 0.0;    // Straight: path length (> 0)
  double radius_m = 0.0;    // Arc: radius of the circle (> 0)
  double angle_deg = 0.0;   // Arc, Turn: heading change, positive = left (counter-clockwise)
  double speed_mps = 0.0;   // Straight, Arc: path speed (> 0)
  double rate_deg_s = 0.0;  // Turn: yaw rate magnitude (> 0)
};

struct TrajectorySpec {
  Pose2 start;
  std::vector<TrajectorySegment> segments;
};

class Trajectory {
 public:
  // Lays the segments end to end from spec.start. Throws std::invalid_argument when a segment
  // has a non-positive length, radius, speed or rate, a zero angle, or there are no segments.
  explicit Trajectory(const TrajectorySpec& spec);

  // Time from the start of the first segment to the end of the last one.
  double duration_s() const { return duration_s_; }
  // Path length of base_footprint (turns on the spot add nothing).
  double length_m() const { return length_m_; }
  // Pose of base_footprint in the world at time t_s (clamped to [0, duration_s()]).
  Pose2 at(double t_s) const;
  // Velocity of base_footprint at t_s: of the segment driven then (zero outside [0, duration]).
  Twist2 velocity_at(double t_s) const;

 private:
  struct Piece {
    TrajectorySegment segment;
    Pose2 start;
    double t0_s = 0.0;
    double duration_s = 0.0;
  };
  const Piece& piece_at(double t_s) const;
  static Pose2 pose_in_piece(const Piece& piece, double dt_s);

  std::vector<Piece> pieces_;
  double duration_s_ = 0.0;
  double length_m_ = 0.0;
};

}  // namespace omni
