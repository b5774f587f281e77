#include "sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace omni {
namespace {

constexpr double kDeg = M_PI / 180.0;

double sign_of(double v) {
  return v < 0.0 ? -1.0 : 1.0;
}

void require_positive(double v, const char* what, std::size_t index) {
  if (!(v > 0.0)) {
    throw std::invalid_argument("trajectory segment " + std::to_string(index) + ": " + what + " must be > 0 (got " +
                                std::to_string(v) + ")");
  }
}

// Checks one segment and returns its duration.
double segment_duration_s(const TrajectorySegment& s, std::size_t index) {
  using K = TrajectorySegment::Kind;
  if ((s.kind == K::Arc || s.kind == K::Turn) && s.angle_deg == 0.0) {
    throw std::invalid_argument("trajectory segment " + std::to_string(index) + ": angle_deg must be non-zero");
  }
  if (!std::isfinite(s.climb_mps) || !std::isfinite(s.dz_m)) {
    throw std::invalid_argument("trajectory segment " + std::to_string(index) + ": climb_mps and dz_m must be finite");
  }
  if (s.kind != K::Climb && s.kind != K::Hover && s.climb_mps != 0.0 && s.dz_m != 0.0) {
    throw std::invalid_argument("trajectory segment " + std::to_string(index) + ": give climb_mps or dz_m, not both");
  }
  if (s.kind == K::Hover && (s.climb_mps != 0.0 || s.dz_m != 0.0)) {
    throw std::invalid_argument("trajectory segment " + std::to_string(index) +
                                ": a hover does not climb (use a climb segment)");
  }
  switch (s.kind) {
    case K::Straight:
      require_positive(s.length_m, "length_m", index);
      require_positive(s.speed_mps, "speed_mps", index);
      return s.length_m / s.speed_mps;
    case K::Arc:
      require_positive(s.radius_m, "radius_m", index);
      require_positive(s.speed_mps, "speed_mps", index);
      return s.radius_m * std::abs(s.angle_deg) * kDeg / s.speed_mps;
    case K::Turn:
      require_positive(s.rate_deg_s, "rate_deg_s", index);
      return std::abs(s.angle_deg) / s.rate_deg_s;
    case K::Climb:
      if (s.dz_m == 0.0) {
        throw std::invalid_argument("trajectory segment " + std::to_string(index) + ": dz_m must be non-zero");
      }
      require_positive(s.speed_mps, "speed_mps", index);
      return std::abs(s.dz_m) / s.speed_mps;
    case K::Hover:
      require_positive(s.duration_s, "duration_s", index);
      return s.duration_s;
  }
  return 0.0;
}

// Constant vertical speed of a segment that lasts duration_s.
double segment_vz_mps(const TrajectorySegment& s, double duration_s) {
  using K = TrajectorySegment::Kind;
  if (s.kind == K::Climb) return sign_of(s.dz_m) * s.speed_mps;
  if (s.kind == K::Hover) return 0.0;
  return s.dz_m != 0.0 ? s.dz_m / duration_s : s.climb_mps;
}

// 3D path length: the horizontal length combined with the height change.
double segment_length_m(const TrajectorySegment& s, double duration_s) {
  using K = TrajectorySegment::Kind;
  double horizontal_m = 0.0;
  if (s.kind == K::Straight) horizontal_m = s.length_m;
  if (s.kind == K::Arc) horizontal_m = s.radius_m * std::abs(s.angle_deg) * kDeg;
  const double dz_m = segment_vz_mps(s, duration_s) * duration_s;
  return dz_m == 0.0 ? horizontal_m : std::hypot(horizontal_m, dz_m);
}

}  // namespace

Trajectory::Trajectory(const TrajectorySpec& spec) {
  if (spec.segments.empty()) throw std::invalid_argument("trajectory has no segments");
  if (!std::isfinite(spec.start_z_m)) {
    throw std::invalid_argument("trajectory start z must be finite");
  }
  Pose2 pose = spec.start;
  pose.yaw_rad = wrap_angle_rad(pose.yaw_rad);
  double z_m = spec.start_z_m;
  for (std::size_t i = 0; i < spec.segments.size(); ++i) {
    const TrajectorySegment& s = spec.segments[i];
    const double piece_s = segment_duration_s(s, i);
    Piece piece{s, pose, duration_s_, piece_s, z_m, segment_vz_mps(s, piece_s)};
    pose = pose_in_piece(piece, piece.duration_s);
    z_m += piece.vz_mps * piece.duration_s;
    duration_s_ += piece.duration_s;
    length_m_ += segment_length_m(piece.segment, piece.duration_s);
    pieces_.push_back(piece);
  }
}

const Trajectory::Piece& Trajectory::piece_at(double t_s) const {
  // First piece whose end lies after t_s; the last piece for t_s at or beyond the end.
  const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), t_s,
                                   [](double t, const Piece& p) { return t < p.t0_s + p.duration_s; });
  return it == pieces_.end() ? pieces_.back() : *it;
}

Pose2 Trajectory::pose_in_piece(const Piece& piece, double dt_s) {
  using K = TrajectorySegment::Kind;
  const TrajectorySegment& s = piece.segment;
  const Pose2& p0 = piece.start;
  const double dir = sign_of(s.angle_deg);
  switch (s.kind) {
    case K::Straight: {
      const double d = s.speed_mps * dt_s;
      return {p0.x_m + d * std::cos(p0.yaw_rad), p0.y_m + d * std::sin(p0.yaw_rad), p0.yaw_rad};
    }
    case K::Arc: {
      // Centre on the left (dir > 0) or right of the heading; p = c - dir R n(yaw), with
      // n(yaw) = (-sin yaw, cos yaw) the left normal.
      const double R = s.radius_m;
      const double cx = p0.x_m - dir * R * std::sin(p0.yaw_rad);
      const double cy = p0.y_m + dir * R * std::cos(p0.yaw_rad);
      const double yaw = p0.yaw_rad + dir * s.speed_mps * dt_s / R;
      return {cx + dir * R * std::sin(yaw), cy - dir * R * std::cos(yaw), wrap_angle_rad(yaw)};
    }
    case K::Turn:
      return {p0.x_m, p0.y_m, wrap_angle_rad(p0.yaw_rad + dir * s.rate_deg_s * kDeg * dt_s)};
    case K::Climb:
    case K::Hover:
      return p0;
  }
  return p0;
}

Pose2 Trajectory::at(double t_s) const {
  const double t = std::clamp(t_s, 0.0, duration_s_);
  const Piece& piece = piece_at(t);
  return pose_in_piece(piece, std::min(t - piece.t0_s, piece.duration_s));
}

double Trajectory::z_at(double t_s) const {
  const double t = std::clamp(t_s, 0.0, duration_s_);
  const Piece& piece = piece_at(t);
  return piece.z0_m + piece.vz_mps * std::min(t - piece.t0_s, piece.duration_s);
}

Twist2 Trajectory::velocity_at(double t_s) const {
  using K = TrajectorySegment::Kind;
  if (t_s < 0.0 || t_s > duration_s_) return {};
  const Piece& piece = piece_at(t_s);
  const TrajectorySegment& s = piece.segment;
  const double dir = sign_of(s.angle_deg);
  if (s.kind == K::Climb || s.kind == K::Hover) return {0.0, 0.0, 0.0, piece.vz_mps};
  if (s.kind == K::Turn) return {0.0, 0.0, dir * s.rate_deg_s * kDeg, piece.vz_mps};
  const double yaw = pose_in_piece(piece, t_s - piece.t0_s).yaw_rad;
  const double yaw_rate = s.kind == K::Arc ? dir * s.speed_mps / s.radius_m : 0.0;
  return {s.speed_mps * std::cos(yaw), s.speed_mps * std::sin(yaw), yaw_rate, piece.vz_mps};
}

}  // namespace omni
