#include "cone_projection/side_choice.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace omni {

namespace {

struct Candidates {
  double to_left = 0.0, to_right = 0.0;  // angles from each mirror candidate to the DOA bearing
};

std::optional<Candidates> candidate_angles(const Detection& detection) {
  if (!detection.doa_theta_rad) return std::nullopt;
  const Vec3 v(detection.v_dir_world.x(), detection.v_dir_world.y(), 0.0);
  const double theta = *detection.doa_theta_rad;
  const Vec3 b3 = detection.q_world_radar * Vec3(std::cos(theta), std::sin(theta), 0.0);
  const Vec3 b(b3.x(), b3.y(), 0.0);
  if (v.norm() < 1e-9 || b.norm() < 1e-9) return std::nullopt;
  const Vec3 v_hat = v.normalized(), b_hat = b.normalized();
  const double alpha = std::acos(std::clamp(detection.ratio, -1.0, 1.0));
  const Vec3 left_normal = Vec3::UnitZ().cross(v_hat);
  auto angle_to_bearing = [&](double sign) {
    const Vec3 u = std::cos(alpha) * v_hat + sign * std::sin(alpha) * left_normal;
    return std::acos(std::clamp(u.dot(b_hat), -1.0, 1.0));
  };
  return Candidates{angle_to_bearing(1.0), angle_to_bearing(-1.0)};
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
  if (!c) return 0.0;
  const double tolerance = model.tolerance_deg * M_PI / 180.0;
  if (std::min(c->to_left, c->to_right) > tolerance) return 0.0;
  const double snr = std::pow(10.0, detection.snr_db / 10.0);
  const double coherence = std::clamp(detection.doa_coherence, 1e-6, 1.0);
  const double term_var = std::max(-2.0 * std::log(coherence), snr > 0.0 ? 1.0 / snr : 1.0);
  const double phase_var = term_var / static_cast<double>(std::max(1, model.window_points));
  const double cos_theta = std::max(0.05, std::cos(*detection.doa_theta_rad));
  const double sine_per_phase = model.phase_to_sine / cos_theta;
  const double floor = model.floor_deg * M_PI / 180.0;
  const double var = phase_var * sine_per_phase * sine_per_phase + floor * floor;
  if (!(var > 0.0)) return 0.0;
  const double llr = (c->to_right * c->to_right - c->to_left * c->to_left) / (2.0 * var) /
                     static_cast<double>(std::max(1, model.window_points));
  return std::clamp(llr, -model.max_abs, model.max_abs);
}

std::optional<double> doa_mismatch_rad(const Detection& detection, PathSide side) {
  if (side == PathSide::Unknown) return std::nullopt;
  const std::optional<Candidates> c = candidate_angles(detection);
  if (!c) return std::nullopt;
  return side == PathSide::Left ? c->to_left : c->to_right;
}

}  // namespace omni
