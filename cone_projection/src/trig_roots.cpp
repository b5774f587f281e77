#include "trig_roots.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>

namespace omni {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

double wrap_2pi(double phi) {
  double w = std::fmod(phi, kTwoPi);
  if (w < 0.0) w += kTwoPi;
  return w >= kTwoPi ? 0.0 : w;
}

// Zeros of a0 + a1 cos + b1 sin: rho cos(phi - psi) = -a0.
void linear_zeros(double a0, double a1, double b1, double scale, std::vector<double>& out) {
  const double rho = std::hypot(a1, b1);
  if (rho <= 1e-14 * scale) return;
  const double q = -a0 / rho;
  if (q > 1.0 + 1e-9 || q < -1.0 - 1e-9) return;
  const double psi = std::atan2(b1, a1);
  const double delta = std::acos(std::clamp(q, -1.0, 1.0));
  out.push_back(wrap_2pi(psi + delta));
  out.push_back(wrap_2pi(psi - delta));
}

// Newton steps on f from phi; keeps the start when the steps do not reduce |f|.
double polish(const TrigPoly2& f, double phi) {
  double best = phi, best_abs = std::abs(f(phi));
  double x = phi;
  for (int i = 0; i < 8 && best_abs > 0.0; ++i) {
    const double d = f.derivative(x);
    if (d == 0.0) break;
    x -= f(x) / d;
    const double a = std::abs(f(x));
    if (a < best_abs) {
      best = x;
      best_abs = a;
    }
  }
  return wrap_2pi(best);
}

}  // namespace

double TrigPoly2::operator()(double phi) const {
  return a0 + a1 * std::cos(phi) + b1 * std::sin(phi) + a2 * std::cos(2.0 * phi) + b2 * std::sin(2.0 * phi);
}

double TrigPoly2::derivative(double phi) const {
  return -a1 * std::sin(phi) + b1 * std::cos(phi) - 2.0 * a2 * std::sin(2.0 * phi) + 2.0 * b2 * std::cos(2.0 * phi);
}

std::vector<double> trig_poly_zeros(const TrigPoly2& f) {
  std::vector<double> out;
  const double scale = std::max({std::abs(f.a0), std::abs(f.a1), std::abs(f.b1), std::abs(f.a2), std::abs(f.b2)});
  if (scale == 0.0) return out;
  const double c2_abs = 0.5 * std::hypot(f.a2, f.b2);
  if (c2_abs <= 1e-12 * scale) {
    linear_zeros(f.a0, f.a1, f.b1, scale, out);
  } else {
    // z^2 f(z) = conj(c2) + conj(c1) z + a0 z^2 + c1 z^3 + c2 z^4 with c_k = (a_k - i b_k) / 2.
    using C = std::complex<double>;
    const C c1(0.5 * f.a1, -0.5 * f.b1), c2(0.5 * f.a2, -0.5 * f.b2);
    const C coeff[4] = {std::conj(c2), std::conj(c1), C(f.a0, 0.0), c1};  // ascending, monic after / c2
    Eigen::Matrix4cd companion = Eigen::Matrix4cd::Zero();
    for (int i = 1; i < 4; ++i) companion(i, i - 1) = 1.0;
    for (int i = 0; i < 4; ++i) companion(i, 3) = -coeff[i] / c2;
    const Eigen::ComplexEigenSolver<Eigen::Matrix4cd> solver(companion, false);
    for (int i = 0; i < 4; ++i) {
      const C z = solver.eigenvalues()(i);
      // Generous: near-double roots split off the unit circle by ~sqrt(eps); extras are harmless.
      if (std::abs(std::abs(z) - 1.0) < 0.05) out.push_back(std::arg(z));
    }
  }
  // Keep the raw angle as well: a Newton step may jump to a neighbouring zero.
  const std::size_t n_raw = out.size();
  for (std::size_t i = 0; i < n_raw; ++i) {
    out[i] = wrap_2pi(out[i]);
    out.push_back(polish(f, out[i]));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace omni
