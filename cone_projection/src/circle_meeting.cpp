#include "cone_projection/circle_meeting.hpp"

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <cstdint>
#include <limits>

namespace omni {
namespace {

constexpr int kSamples = 720;
constexpr double kParallelRad = 1e-4;

// Closed-form meeting of circles in parallel planes (see meet_circles).
CircleMeeting meet_parallel(const Circle3& a, const Circle3& b, double tolerance_m) {
  CircleMeeting out;
  const Vec3& n = a.normal;
  const double s_a = a.centre.dot(n), s_b = b.centre.dot(n);
  const double along_m = s_b - s_a, s_mid = 0.5 * (s_a + s_b);
  const Vec3 c_a = a.centre + (s_mid - s_a) * n;
  const Vec3 c_b = b.centre + (s_mid - s_b) * n;
  const Vec3 D = c_b - c_a;
  const double d = D.norm(), ra = a.radius, rb = b.radius;
  if (d < 1e-12 * std::max(1.0, ra + rb)) {  // coaxial: all or nothing in common
    out.gap_m = std::hypot(along_m, ra - rb);
    return out;
  }
  const Vec3 e = D / d;
  const double miss = d > ra + rb ? d - ra - rb : (d < std::abs(ra - rb) ? std::abs(ra - rb) - d : 0.0);
  out.gap_m = std::hypot(along_m, miss);
  if (out.gap_m > tolerance_m) return out;
  if (miss > 0.0) {
    // Nearest points lie on the line of centres: outside each other, or one inside the other.
    Vec3 p_a, p_b;
    if (d > ra + rb) {
      p_a = c_a + ra * e;
      p_b = c_b - rb * e;
    } else if (ra > rb) {
      p_a = c_a + ra * e;
      p_b = c_b + rb * e;
    } else {
      p_a = c_a - ra * e;
      p_b = c_b - rb * e;
    }
    out.points_world.push_back(0.5 * (p_a + p_b));
    return out;
  }
  const double x = (ra * ra - rb * rb + d * d) / (2.0 * d);
  const double h = std::sqrt(std::max(0.0, ra * ra - x * x));
  const Vec3 foot = c_a + x * e;
  if (h < 1e-9) {
    out.points_world.push_back(foot);
  } else {
    const Vec3 m = n.cross(e);  // normal of the mirror plane through both centres and n
    out.points_world.push_back(foot + h * m);
    out.points_world.push_back(foot - h * m);
  }
  return out;
}

}  // namespace

bool parallel_circles(const Circle3& a, const Circle3& b) {
  return a.normal.cross(b.normal).norm() < std::sin(kParallelRad);
}

std::vector<CircleApproach> closest_approaches(const Circle3& a, const Circle3& b) {
  if (a.radius <= 0.0) {
    return {{a.centre, nearest_point_on_circle(a.centre, b), point_circle_distance(a.centre, b)}};
  }
  // Named variables, not a structured binding: clang 14 (the fuzz build) cannot capture those.
  const std::pair<Vec3, Vec3> basis = circle_basis(a.normal);
  const Vec3& e1 = basis.first;
  const Vec3& e2 = basis.second;
  auto point_a = [&](double phi) { return a.centre + a.radius * (std::cos(phi) * e1 + std::sin(phi) * e2); };
  auto f = [&](double phi) {
    const double dist = point_circle_distance(point_a(phi), b);
    return dist * dist;
  };
  const double step = 2.0 * M_PI / kSamples;
  std::vector<double> samples(kSamples);
  for (int i = 0; i < kSamples; ++i) samples[static_cast<std::size_t>(i)] = f(i * step);
  auto at = [&](int i) { return samples[static_cast<std::size_t>((i + kSamples) % kSamples)]; };
  std::vector<int> minima;
  for (int i = 0; i < kSamples; ++i) {
    if (at(i) < at(i - 1) && at(i) <= at(i + 1)) minima.push_back(i);
  }
  if (minima.empty()) {  // constant distance (coaxial): any point is a closest one
    minima.push_back(static_cast<int>(std::min_element(samples.begin(), samples.end()) - samples.begin()));
  }
  std::vector<CircleApproach> out;
  for (const int i : minima) {
    std::uintmax_t max_iter = 200;
    const auto best = boost::math::tools::brent_find_minima(f, (i - 1) * step, (i + 1) * step,
                                                            std::numeric_limits<double>::digits / 2, max_iter);
    const Vec3 on_a = point_a(best.first);
    const CircleApproach approach{on_a, nearest_point_on_circle(on_a, b), std::sqrt(std::max(0.0, best.second))};
    const bool duplicate = std::any_of(out.begin(), out.end(), [&](const CircleApproach& o) {
      return (o.on_a - approach.on_a).norm() < 1e-7 * std::max(1.0, a.radius);
    });
    if (!duplicate) out.push_back(approach);
  }
  std::sort(out.begin(), out.end(), [](const CircleApproach& x, const CircleApproach& y) { return x.gap_m < y.gap_m; });
  return out;
}

CircleMeeting meet_circles(const Circle3& a, const Circle3& b, double gap_tolerance_m) {
  if (parallel_circles(a, b) && a.radius > 0.0 && b.radius > 0.0) return meet_parallel(a, b, gap_tolerance_m);
  CircleMeeting out;
  const std::vector<CircleApproach> approaches = closest_approaches(a, b);
  out.gap_m = approaches.front().gap_m;
  for (const CircleApproach& c : approaches) {  // smallest gaps first; two circles meet at most twice
    if (c.gap_m <= gap_tolerance_m && out.points_world.size() < 2) out.points_world.push_back(0.5 * (c.on_a + c.on_b));
  }
  return out;
}

}  // namespace omni
