#pragma once
// Shared by the raw-chain tests: echoes rendered to packed words, transformed, peaks fitted.

#include <cmath>
#include <complex>
#include <optional>
#include <random>
#include <vector>

#include "doppler/peaks.hpp"
#include "radar_io/signal/range_processor.hpp"
#include "sim/echo_model.hpp"
#include "sim/raw_sim.hpp"

namespace omni::testing_raw {

inline Echo echo_at(double range_m, double amplitude_v, double azimuth_deg = 0.0, double closing_mps = 0.0) {
  Echo e;
  e.range_m = range_m;
  e.amplitude_v = amplitude_v;
  e.azimuth_rad = azimuth_deg * M_PI / 180.0;
  e.closing_speed_mps = closing_mps;
  return e;
}

// One rendered sweep (seeded) of the given echoes.
inline RadarEcho render(const std::vector<Echo>& echoes, const RadarParams& params, const SimOptions& sim,
                        std::uint64_t seed = 1) {
  RawEchoRenderer renderer(params, sim);
  std::mt19937_64 rng(seed);
  RadarEcho echo;
  renderer.render(echoes, 0.0, rng, echo);
  return echo;
}

inline RangeProfile transform(const RadarEcho& echo, const RadarParams& params, RangeFftMode mode) {
  RangeProcessor processor(params, RangeFftOptions{mode});
  std::vector<SweepProfile> out;
  processor.process(echo, out);
  return out.empty() ? RangeProfile{} : out.front().profile;
}

struct FittedPeak {
  double bin = 0.0;     // interpolated position
  double height = 0.0;  // interpolated magnitude (V)
  double dphi = 0.0;    // arg(S1 conj(S2)) at the maximum bin
};

// The local maximum of |s1| within 2 bins of expected_bin, with the Gaussian 3-point fit the
// Doppler stage uses; nullopt when there is none.
inline std::optional<FittedPeak> peak_near(const std::vector<cfloat>& s1, const std::vector<cfloat>& s2,
                                           double expected_bin) {
  const int n = static_cast<int>(s1.size());
  int best = -1;
  for (int k = std::max(1, static_cast<int>(std::floor(expected_bin - 2)));
       k <= std::min(n - 2, static_cast<int>(std::ceil(expected_bin + 2))); ++k) {
    const float m = std::abs(s1[static_cast<std::size_t>(k)]);
    if (m >= std::abs(s1[static_cast<std::size_t>(k - 1)]) && m >= std::abs(s1[static_cast<std::size_t>(k + 1)]) &&
        (best < 0 || m > std::abs(s1[static_cast<std::size_t>(best)])))
      best = k;
  }
  if (best < 0) return std::nullopt;
  const auto b = static_cast<std::size_t>(best);
  const auto fit = fit_gaussian3(std::abs(s1[b - 1]), std::abs(s1[b]), std::abs(s1[b + 1]));
  if (!fit) return std::nullopt;
  return FittedPeak{best + fit->offset_bins, fit->height, std::arg(s1[b] * std::conj(s2[b]))};
}

inline double wrap_rad(double a) {
  return std::remainder(a, 2.0 * M_PI);
}

}  // namespace omni::testing_raw
