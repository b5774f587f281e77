#pragma once
// Zeros of low-degree trigonometric polynomials on [0, 2 pi) (internal to cone_projection).

#include <vector>

namespace omni {

// f(phi) = a0 + a1 cos(phi) + b1 sin(phi) + a2 cos(2 phi) + b2 sin(2 phi).
struct TrigPoly2 {
  double a0 = 0.0, a1 = 0.0, b1 = 0.0, a2 = 0.0, b2 = 0.0;

  double operator()(double phi) const;
  double derivative(double phi) const;
};

// Every zero of f in [0, 2 pi), and possibly a few extra angles: callers use the result as
// breakpoints and classify the pieces between them, so spare breakpoints are harmless while a
// missed zero is not. Degree 2: the roots of the quartic z^2 f on the unit circle z = e^{i phi}
// (companion matrix), polished by Newton steps on f; degree 1 in closed form. A polynomial that
// is zero everywhere has no breakpoints.
std::vector<double> trig_poly_zeros(const TrigPoly2& f);

}  // namespace omni
