#include "cone_projection/pass_alignment.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

namespace omni {
namespace {

Eigen::Matrix2d rotation(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  return R;
}

// dR/dyaw applied to v.
Vec2 rotation_derivative(double yaw, const Vec2& v) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return Vec2(-s * v.x() - c * v.y(), c * v.x() - s * v.y());
}

// Chi-square of 2 degrees of freedom at 3 standard deviations (98.9 %).
constexpr double kGateChi2 = 9.0;

// Removes rows and columns [i, i + n) of a square matrix.
void remove_block(Eigen::MatrixXd& P, Eigen::Index i, Eigen::Index n) {
  const Eigen::Index N = P.rows(), tail = N - i - n;
  P.block(i, 0, tail, N) = P.block(i + n, 0, tail, N).eval();
  P.block(0, i, N, tail) = P.block(0, i + n, N, tail).eval();
  P.conservativeResize(N - n, N - n);
}

}  // namespace

PassAlignment::PassAlignment(const PassAlignmentOptions& options)
    : options_(options), x_(Eigen::VectorXd::Zero(3)), P_(Eigen::MatrixXd::Zero(3, 3)) {}

void PassAlignment::advance(const Vec2& x_odom) {
  if (!body_) {
    body_ = x_odom;
    return;
  }
  const Vec2 step = x_odom - *body_;
  const double travel_m = step.norm();
  if (travel_m <= 0.0) return;
  // The same correction parametrised at the new position: delta' = delta + (R(yaw) - I) step.
  const double yaw = x_(2);
  const Vec2 d_yaw = rotation_derivative(yaw, step);
  x_.head<2>() += (rotation(yaw) - Eigen::Matrix2d::Identity()) * step;
  // P = F P F' with F the identity but for F(0..1, 2) = d_yaw: rows then columns 0 and 1.
  P_.row(0) += d_yaw.x() * P_.row(2);
  P_.row(1) += d_yaw.y() * P_.row(2);
  P_.col(0) += d_yaw.x() * P_.col(2);
  P_.col(1) += d_yaw.y() * P_.col(2);
  // The odometry's new error over the step.
  const double q_t = options_.translation_noise_per_sqrt_m * options_.translation_noise_per_sqrt_m * travel_m;
  const double s_yaw = options_.yaw_noise_deg_per_sqrt_m * M_PI / 180.0;
  P_(0, 0) += q_t;
  P_(1, 1) += q_t;
  P_(2, 2) += s_yaw * s_yaw * travel_m;
  body_ = x_odom;
}

Vec2 PassAlignment::apply(const Vec2& p_odom) const {
  const Vec2 b = body_.value_or(Vec2::Zero());
  return b + x_.head<2>() + rotation(x_(2)) * (p_odom - b);
}

Eigen::Matrix<double, 2, 3> PassAlignment::jacobian(const Vec2& p_odom) const {
  const Vec2 b = body_.value_or(Vec2::Zero());
  Eigen::Matrix<double, 2, 3> J;
  J.leftCols<2>().setIdentity();
  J.col(2) = rotation_derivative(x_(2), p_odom - b);
  return J;
}

bool PassAlignment::observe(const SourceKey& key, const Vec2& centre_odom, const Eigen::Matrix2d& cov, bool final) {
  if (!cov.allFinite() || !centre_odom.allFinite()) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> axes(cov);
  if (!(axes.eigenvalues().maxCoeff() <= options_.max_fit_sigma_m * options_.max_fit_sigma_m)) return false;
  const auto seen = seen_.find(key);
  if (seen != seen_.end() && seen->second) return false;  // matched once already
  const long n = landmarks();
  // The fit's error in the map frame, floored.
  const Eigen::Matrix2d R = rotation(x_(2));
  const double floor2 = options_.fit_sigma_floor_m * options_.fit_sigma_floor_m;
  const Eigen::Matrix2d fit_cov = R * cov * R.transpose() + floor2 * Eigen::Matrix2d::Identity();
  const Vec2 predicted = apply(centre_odom);
  const Eigen::Matrix<double, 2, 3> J = jacobian(centre_odom);
  // The nearest landmark, and the distance of the next.
  long best = -1;
  double best_d = std::numeric_limits<double>::infinity(), second_d = best_d;
  for (long i = 0; i < n; ++i) {
    const double d = (landmark(i) - predicted).norm();
    if (d < best_d) {
      second_d = best_d;
      best_d = d;
      best = i;
    } else if (d < second_d) {
      second_d = d;
    }
  }
  if (best >= 0 && best_d <= options_.gate_m && second_d > 2.0 * options_.gate_m) {
    // h(x) = map(c) - L_best, observed as 0 with the fit's error: H = [J, 0.., -I, 0..].
    const Eigen::Index N = x_.size();
    const Eigen::Index l = 3 + 2 * best;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, N);
    H.leftCols<3>() = J;
    H.block<2, 2>(0, l) = -Eigen::Matrix2d::Identity();
    const Vec2 innovation = landmark(best) - predicted;
    const Eigen::MatrixXd PHt = P_ * H.transpose();
    const Eigen::Matrix2d S = H * PHt + fit_cov;
    const Eigen::Matrix2d S_inv = S.inverse();
    if (innovation.dot(S_inv * innovation) <= kGateChi2) {
      const Eigen::MatrixXd K = PHt * S_inv;
      x_ += K * innovation;
      P_ -= K * PHt.transpose();
      P_ = 0.5 * (P_ + P_.transpose());
      seen_[key] = true;
      ++matches_;
      return true;
    }
  }
  seen_.emplace(key, false);
  if (final && best_d > 2.0 * options_.gate_m) {  // not beside a landmark it failed to match
    if (n >= kMaxLandmarks) forget_oldest_landmark();
    const Eigen::Index N = x_.size();
    // A new landmark at map(c): correlated with the correction it was placed by.
    const Eigen::MatrixXd G_P = J * P_.topRows<3>();  // 2 x N
    x_.conservativeResize(N + 2);
    x_.tail<2>() = predicted;
    P_.conservativeResize(N + 2, N + 2);
    P_.bottomLeftCorner(2, N) = G_P;
    P_.topRightCorner(N, 2) = G_P.transpose();
    P_.bottomRightCorner<2, 2>() = J * P_.topLeftCorner<3, 3>() * J.transpose() + fit_cov;
  }
  return false;
}

void PassAlignment::forget_oldest_landmark() {
  const Eigen::Index N = x_.size();
  x_.segment(3, N - 5) = x_.tail(N - 5).eval();
  x_.conservativeResize(N - 2);
  remove_block(P_, 3, 2);  // marginalised: its rows and columns go
}

Vec3 PassAlignment::to_map(const Vec3& p_odom) const {
  const Vec2 xy = apply(p_odom.head<2>());
  return Vec3(xy.x(), xy.y(), p_odom.z());
}

}  // namespace omni
