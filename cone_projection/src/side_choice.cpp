#include "cone_projection/side_choice.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace omni {

namespace {

struct Candidates {
  double to_left = 0.0, to_right = 0.0;  // angles from each mirror candidate to the DOA bearing
};

// The horizontal bearing the DOA implies: the boresight turned by theta in the sensor frame.
std::optional<Vec3> doa_direction(const Detection& detection) {
  if (!detection.doa_theta_rad) return std::nullopt;
  const double theta = *detection.doa_theta_rad;
  const Vec3 b3 = detection.q_world_radar * Vec3(std::cos(theta), std::sin(theta), 0.0);
  const Vec3 b(b3.x(), b3.y(), 0.0);
  if (b.norm() < 1e-9) return std::nullopt;
  return b.normalized();
}

double angle_between(const Vec3& u, const Vec3& b_hat) {
  return std::acos(std::clamp(u.dot(b_hat), -1.0, 1.0));
}

std::optional<Candidates> candidate_angles(const Detection& detection) {
  const std::optional<Vec3> b_hat = doa_direction(detection);
  const Vec3 v(detection.v_dir_world.x(), detection.v_dir_world.y(), 0.0);
  if (!b_hat || v.norm() < 1e-9) return std::nullopt;
  const Vec3 v_hat = v.normalized();
  const double alpha = std::acos(std::clamp(detection.ratio, -1.0, 1.0));
  const Vec3 left_normal = Vec3::UnitZ().cross(v_hat);
  auto candidate = [&](double sign) { return Vec3(std::cos(alpha) * v_hat + sign * std::sin(alpha) * left_normal); };
  return Candidates{angle_between(candidate(1.0), *b_hat), angle_between(candidate(-1.0), *b_hat)};
}

// The candidates of a reflector at p_xy: the bearing to it and to its mirror image across the
// path line, the one on the left of the travel direction first.
std::optional<Candidates> reflector_angles(const Detection& detection, const Vec2& p_xy) {
  const std::optional<Vec3> b_hat = doa_direction(detection);
  const Vec2 v = detection.v_dir_world.head<2>();
  if (!b_hat || v.norm() < 1e-9) return std::nullopt;
  const Vec2 v_hat = v.normalized(), left(-v_hat.y(), v_hat.x());
  const Vec2 rel = p_xy - detection.p_world_radar.head<2>();
  const double along = rel.dot(v_hat), off = std::abs(rel.dot(left));
  const Vec2 l2 = along * v_hat + off * left, r2 = along * v_hat - off * left;
  if (l2.norm() < 1e-9) return std::nullopt;
  const Vec3 ul(l2.x(), l2.y(), 0.0), ur(r2.x(), r2.y(), 0.0);
  return Candidates{angle_between(ul.normalized(), *b_hat), angle_between(ur.normalized(), *b_hat)};
}

// The variance of one detection's DOA bearing (rad^2) by the model; 0 when it has none.
double bearing_variance(const Detection& detection, const SideEvidenceModel& model) {
  if (!detection.doa_theta_rad) return 0.0;
  const double snr = std::pow(10.0, detection.snr_db / 10.0);
  const double coherence = std::clamp(detection.doa_coherence, 1e-6, 1.0);
  const double term_var = std::max(-2.0 * std::log(coherence), snr > 0.0 ? 1.0 / snr : 1.0);
  const double phase_var = term_var / static_cast<double>(std::max(1, model.window_points));
  const double cos_theta = std::max(0.05, std::cos(*detection.doa_theta_rad));
  const double sine_per_phase = model.phase_to_sine / cos_theta;
  const double floor = model.floor_deg * M_PI / 180.0;
  return phase_var * sine_per_phase * sine_per_phase + floor * floor;
}

double log_likelihood_ratio(const Detection& detection, const Candidates& c, const SideEvidenceModel& model) {
  const double tolerance = model.tolerance_deg * M_PI / 180.0;
  if (std::min(c.to_left, c.to_right) > tolerance) return 0.0;
  const double var = bearing_variance(detection, model);
  if (!(var > 0.0)) return 0.0;
  const double llr = (c.to_right * c.to_right - c.to_left * c.to_left) / (2.0 * var) /
                     static_cast<double>(std::max(1, model.window_points));
  return std::clamp(llr, -model.max_abs, model.max_abs);
}

}  // namespace

PathSide choose_side(const Detection& detection, double min_separation_deg) {
  const std::optional<Candidates> c = candidate_angles(detection);
  if (!c) return PathSide::Unknown;
  if (std::abs(c->to_left - c->to_right) < min_separation_deg * M_PI / 180.0) return PathSide::Unknown;
  return c->to_left < c->to_right ? PathSide::Left : PathSide::Right;
}

double side_log_likelihood_ratio(const Detection& detection, const SideEvidenceModel& model) {
  const std::optional<Candidates> c = candidate_angles(detection);
  return c ? log_likelihood_ratio(detection, *c, model) : 0.0;
}

double side_log_likelihood_ratio_toward(const Detection& detection, const Vec2& reflector_xy,
                                        const SideEvidenceModel& model) {
  const std::optional<Candidates> c = reflector_angles(detection, reflector_xy);
  return c ? log_likelihood_ratio(detection, *c, model) : 0.0;
}

std::optional<DoaBearing> doa_bearing(const Detection& detection, const SideEvidenceModel& model) {
  const std::optional<Vec3> b = doa_direction(detection);
  const double var = bearing_variance(detection, model);
  if (!b || !(var > 0.0)) return std::nullopt;
  return DoaBearing{detection.p_world_radar.head<2>(), b->head<2>().normalized(),
                    std::sqrt(var * static_cast<double>(std::max(1, model.window_points)))};
}

std::optional<double> doa_mismatch_rad(const Detection& detection, PathSide side) {
  if (side == PathSide::Unknown) return std::nullopt;
  const std::optional<Candidates> c = candidate_angles(detection);
  if (!c) return std::nullopt;
  return side == PathSide::Left ? c->to_left : c->to_right;
}

}  // namespace omni
