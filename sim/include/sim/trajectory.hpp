#pragma once
// The robot's path: straight segments, circular arcs and turns on the spot driven one after the
// other at constant speeds. Poses are evaluated analytically (no integration drift).
//
// 3D (drones): the base also has a height z. Every segment may climb at a constant vertical
// speed climb_mps (a straight climb is a slope, an arc a helix, a turn a spiral on the spot);
// Climb segments move only vertically and Hover segments stand still. length_m, speed_mps and
// the arc's radius are horizontal (ground-track) values, so a climbing segment lasts exactly as
// long as a level one. The base never pitches or rolls: T_world_base is a yaw and a
// translation. Ground robots leave z at 0 and climb_mps at 0.

#include <vector>

#include "radar_io/core/pose2.hpp"

namespace omni {

struct TrajectorySegment {
  enum class Kind { Straight, Arc, Turn, Climb, Hover };
  Kind kind = Kind::Straight;
  double length_m = 0.0;    // Straight: path length (> 0)
  double radius_m = 0.0;    // Arc: radius of the circle (> 0)
  double angle_deg = 0.0;   // Arc, Turn: heading change, positive = left (counter-clockwise)
  double speed_mps = 0.0;   // Straight, Arc: path speed (> 0)
  double rate_deg_s = 0.0;  // Turn: yaw rate magnitude (> 0)
  double climb_mps = 0.0;   // Straight, Arc, Turn: vertical speed, positive = up (any sign)
  double dz_m = 0.0;        // Climb: height change, positive = up (non-zero), at speed_mps.
                            // Straight, Arc, Turn: the height change over the segment instead
                            // of climb_mps (at most one of the two is non-zero)
  double duration_s = 0.0;  // Hover: time standing still (> 0)
};

struct TrajectorySpec {
  Pose2 start;
  std::vector<TrajectorySegment> segments;
  double start_z_m = 0.0;  // height of base_footprint at t = 0 (world z)
};

class Trajectory {
 public:
  // Lays the segments end to end from spec.start at spec.start_z_m. Throws std::invalid_argument
  // when a segment has a non-positive length, radius, speed, rate or hover duration, a zero angle
  // or Climb height, a non-finite climb_mps or dz_m, both climb_mps and dz_m, or there are no
  // segments.
  explicit Trajectory(const TrajectorySpec& spec);

  // Time from the start of the first segment to the end of the last one.
  double duration_s() const { return duration_s_; }
  // Path length of base_footprint in 3D (turns on the spot and hovering add nothing; climbs add
  // their height change).
  double length_m() const { return length_m_; }
  // Planar pose of base_footprint in the world at time t_s (clamped to [0, duration_s()]).
  Pose2 at(double t_s) const;
  // Height of base_footprint (world z) at time t_s (clamped like at()).
  double z_at(double t_s) const;
  // The full pose at t_s: at(t_s) lifted to z_at(t_s) (yaw only, no pitch or roll).
  Iso3 T_world_base(double t_s) const { return to_iso3(at(t_s), z_at(t_s)); }
  // Velocity of base_footprint at t_s, vz_mps included: of the segment driven then (zero
  // outside [0, duration]).
  Twist2 velocity_at(double t_s) const;

 private:
  struct Piece {
    TrajectorySegment segment;
    Pose2 start;
    double t0_s = 0.0;
    double duration_s = 0.0;
    double z0_m = 0.0;    // height at the piece's start
    double vz_mps = 0.0;  // constant vertical speed during the piece
  };
  const Piece& piece_at(double t_s) const;
  static Pose2 pose_in_piece(const Piece& piece, double dt_s);

  std::vector<Piece> pieces_;
  double duration_s_ = 0.0;
  double length_m_ = 0.0;
};

}  // namespace omni
