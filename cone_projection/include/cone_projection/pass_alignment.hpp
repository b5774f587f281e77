#pragma once
// Passes aligned on the reflectors they share. A robot that drives past the same reflectors
// again (the two_sensor3d triangles, a patrol) maps them in its odometry's frame, which has
// drifted in between: the heading's random walk moves the map by the heading error times the
// distance travelled (3-5 cm after 6-10 m at 0.2 deg per sqrt(m)), so each pass puts its own copy
// of a pole beside the last. A reflector that a track fit (pair_fusion.hpp) places again where a
// landmark of an earlier pass lies tells the drift since.
//
// PassAlignment is an EKF over the planar correction T_map_odom (x, y, yaw: the odometry drifts
// in those only) and the landmarks' map places: the correction grows uncertain with the travel
// (the odometry's random walks), each re-observed landmark updates both it and the landmark, and a
// fit of a reflector not seen before becomes a landmark. The first pass defines the map frame.
// Pure values, no I/O.

#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "radar_io/core/types.hpp"

namespace omni {

struct PassAlignmentOptions {
  double translation_noise_per_sqrt_m = 0.005;  // odometry's random walk in x and y (m per sqrt(m), 1 sigma)
  double yaw_noise_deg_per_sqrt_m = 0.2;        // ... in yaw (deg per sqrt(m))
  double gate_m = 0.10;                         // a fit matches a landmark only this close (after the correction)
  double max_fit_sigma_m = 0.03;    // fits less certain than this (their covariance's largest axis, m) are ignored
  double fit_sigma_floor_m = 0.01;  // a fit's place is never taken as better known (m): the model's own
                                    // error (a pole's radius, the heading's walk), beyond its covariance
};

class PassAlignment {
 public:
  using SourceKey = std::pair<long, long>;  // e.g. a track pair (radar a's track, radar b's)

  explicit PassAlignment(const PassAlignmentOptions& options);

  // The body moved to `x_odom` (odometry frame, m): the correction's uncertainty grows with the
  // travel since the last call. The first call only sets the start.
  void advance(const Vec2& x_odom);

  // A reflector fit of source `key`, centre_odom (odometry frame, m) with covariance cov (m^2).
  // A live fit (`final` false) is matched to the landmark nearest its corrected place (within
  // gate_m and 3 standard deviations; no other landmark within twice the gate) once per key, and
  // the match updates the correction and the landmark; the final fit of a key that never matched
  // becomes a landmark. Fits with an axis above max_fit_sigma_m are ignored. True when it matched.
  bool observe(const SourceKey& key, const Vec2& centre_odom, const Eigen::Matrix2d& cov, bool final);

  // Maps an odometry-frame point: a rotation by yaw_rad() about the z axis and a shift in x, y.
  Vec3 to_map(const Vec3& p_odom) const;
  double yaw_rad() const { return x_(2); }
  // The correction's rotation (about the z axis), for directions and orientations.
  Eigen::Quaterniond rotation_q() const { return Eigen::Quaterniond(Eigen::AngleAxisd(x_(2), Vec3::UnitZ())); }
  // How far the correction moves the body's latest position (m).
  double shift_m() const { return x_.head<2>().norm(); }

  // The landmarks kept at most (the oldest is forgotten first): the covariance is their square,
  // 1 MiB at this bound, and a landmark is used only where the robot comes back to it.
  static constexpr long kMaxLandmarks = 256;

  long matches() const { return matches_; }
  const Eigen::MatrixXd& covariance() const { return P_; }
  long landmarks() const { return static_cast<long>((x_.size() - 3) / 2); }
  // Landmark i's map place (m).
  Vec2 landmark(long i) const { return x_.segment<2>(3 + 2 * i); }

 private:
  // The corrected place of an odometry point and its Jacobian by the correction's three states.
  Vec2 apply(const Vec2& p_odom) const;
  Eigen::Matrix<double, 2, 3> jacobian(const Vec2& p_odom) const;
  void forget_oldest_landmark();

  PassAlignmentOptions options_;
  std::optional<Vec2> body_;  // the body's latest position (odometry frame)
  // The state: the correction parametrised at body_ (the map place of body_ minus body_, m; the
  // yaw, rad): map(p) = body_ + delta + R(yaw) (p - body_); then the landmarks (x, y each).
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_;
  std::map<SourceKey, bool> seen_;  // keys seen: whether each matched
  long matches_ = 0;
};

}  // namespace omni
