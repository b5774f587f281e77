// The fast range transform's instruction-set paths (radar_io/signal/simd_path.hpp): the dispatcher
// picks a path this CPU runs, RADAR_SIMD and radar.range_fft_simd force one, and every path this
// CPU runs gives the portable reference's output (stage 1 bit-exact, spectra within float
// rounding) and the full transform's within the agreement limits of test_range_fft.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>

#include "fast_kernels.hpp"  // private: the kernels themselves, for the bit-exact stage-1 check
#include "radar_io/signal/range_fft_fast.hpp"
#include "radar_io/signal/range_fft_full.hpp"
#include "radar_io/signal/simd_path.hpp"
#include "support/raw_chain_helpers.hpp"

namespace omni {
namespace {

using namespace testing_raw;

// Sets RADAR_SIMD for the scope (restores it after).
class ScopedSimdEnv {
 public:
  explicit ScopedSimdEnv(const char* value) {
    if (const char* old = std::getenv("RADAR_SIMD")) old_ = old;
    if (value)
      setenv("RADAR_SIMD", value, 1);
    else
      unsetenv("RADAR_SIMD");
  }
  ~ScopedSimdEnv() {
    if (old_.empty())
      unsetenv("RADAR_SIMD");
    else
      setenv("RADAR_SIMD", old_.c_str(), 1);
  }

 private:
  std::string old_;
};

double worst_difference(const RangeProfile& a, const RangeProfile& b, int first_bin) {
  double worst = 0.0;
  for (int k = first_bin; k < b.size(); ++k)
    for (auto member : {&RangeProfile::rx1_up, &RangeProfile::rx2_up, &RangeProfile::rx1_down, &RangeProfile::rx2_down})
      worst = std::max(worst, static_cast<double>(std::abs((a.*member)[static_cast<std::size_t>(k)] -
                                                           (b.*member)[static_cast<std::size_t>(k)])));
  return worst;
}

RangeProfile fast_profile(const RadarEcho& echo, const RadarParams& params, SimdPath path) {
  RangeFftOptions options;
  options.simd = path;
  RangeProcessor processor(params, options);
  std::vector<SweepProfile> out;
  processor.process(echo, out);
  return out.empty() ? RangeProfile{} : out.front().profile;
}

TEST(SimdPaths, DispatcherPicksAPathThisCpuRuns) {
  ScopedSimdEnv env(nullptr);
  const std::vector<SimdPath> paths = supported_simd_paths();
  ASSERT_FALSE(paths.empty());
  EXPECT_EQ(paths.front(), SimdPath::Portable);
  const SimdPath chosen = resolve_simd_path(SimdPath::Auto);
  EXPECT_EQ(chosen, paths.back());  // the best one
#if defined(__x86_64__)
  if (chosen == SimdPath::Avx2) {
    EXPECT_TRUE(__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"));
  }
  if (chosen == SimdPath::Sse42) {
    EXPECT_TRUE(__builtin_cpu_supports("sse4.2"));
  }
  EXPECT_EQ(std::find(paths.begin(), paths.end(), SimdPath::Avx2) != paths.end(),
            __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"));
#endif
  FastRangeFft fft(62500, 187);
  EXPECT_EQ(fft.simd_path(), chosen);
  std::printf("SIMD paths this CPU runs:");
  for (SimdPath p : paths) std::printf(" %s", simd_path_name(p));
  std::printf("; auto = %s\n", simd_path_name(chosen));
}

TEST(SimdPaths, EnvironmentAndOptionForceAPath) {
  {
    ScopedSimdEnv env("portable");
    EXPECT_EQ(resolve_simd_path(SimdPath::Auto), SimdPath::Portable);
    EXPECT_EQ(FastRangeFft(62500, 187).simd_path(), SimdPath::Portable);
  }
  {
    ScopedSimdEnv env("no-such-path");
    EXPECT_THROW(resolve_simd_path(SimdPath::Auto), std::invalid_argument);
  }
  ScopedSimdEnv env(nullptr);
  for (SimdPath p : supported_simd_paths()) EXPECT_EQ(FastRangeFft(62500, 187, p).simd_path(), p);
  EXPECT_EQ(simd_path_from_name("avx2"), SimdPath::Avx2);
  EXPECT_FALSE(simd_path_from_name("avx512"));
}

TEST(SimdPaths, StageOneIsBitExactOnEveryPath) {
  // Random words (every bit pattern the one-bit streams can hold) and all-ones (the lanes' maximum).
  std::mt19937 rng(7);
  std::vector<std::uint32_t> words(4 * 301 + 4);
  for (auto& w : words) w = static_cast<std::uint32_t>(rng());
  std::fill(words.begin() + 40, words.begin() + 80, 0xFFFFFFFFu);
  for (long n : {1L, 2L, 3L, 4L, 5L, 64L, 301L}) {
    std::vector<std::uint64_t> reference(static_cast<std::size_t>(n)), out(static_cast<std::size_t>(n));
    fast_kernels::portable_kernels().swar_groups(words.data(), n, reference.data());
    for (SimdPath p : supported_simd_paths()) {
      std::fill(out.begin(), out.end(), 0);
      fast_kernels::kernels_for(p).swar_groups(words.data(), n, out.data());
      EXPECT_EQ(out, reference) << simd_path_name(p) << ", " << n << " groups";
    }
  }
}

// The sweep lengths of test_range_fft.cpp's agreement tests: both stage-1 kinds (SWAR at 5 ms,
// tables at the shorter ones) and the odd phases of 0.50008 ms.
class SimdAtSweepLength : public ::testing::TestWithParam<double> {};

TEST_P(SimdAtSweepLength, EveryPathMatchesThePortablePathAndTheReference) {
  RadarParams params;
  params.t_sweep_s = GetParam() * 1e-3;
  SimOptions sim;
  sim.noise_v = 0.0;  // as test_range_fft.cpp's bin-by-bin test: only the transforms differ
  const RadarEcho echo =
      render({echo_at(0.8, 0.2, 20.0), echo_at(2.2, 0.05, -30.0, 0.1), echo_at(3.7, 0.03)}, params, sim, 3);
  const RangeProfile reference = fast_profile(echo, params, SimdPath::Portable);
  const RangeProfile full = transform(echo, params, RangeFftMode::Full);
  ASSERT_GT(reference.size(), 8);
  double peak = 0.0;
  for (const cfloat& v : reference.rx1_up) peak = std::max(peak, static_cast<double>(std::abs(v)));
  for (SimdPath p : supported_simd_paths()) {
    const RangeProfile fast = fast_profile(echo, params, p);
    ASSERT_EQ(fast.size(), reference.size()) << simd_path_name(p);
    // The same arithmetic up to float rounding (FMA, summation order): 1e-5 of the strongest bin.
    EXPECT_LT(worst_difference(fast, reference, 0), 1e-5 * peak) << simd_path_name(p);
    // And the full transform within test_range_fft.cpp's bin-by-bin limit.
    EXPECT_LT(worst_difference(fast, full, 8), 0.002) << simd_path_name(p);
  }
}

INSTANTIATE_TEST_SUITE_P(SimdPaths, SimdAtSweepLength, ::testing::Values(0.5, 0.50008, 1.0, 2.0, 5.0),
                         [](const ::testing::TestParamInfo<double>& info) {
                           std::string name = std::to_string(info.param);
                           std::replace(name.begin(), name.end(), '.', '_');
                           return name + "ms";
                         });

}  // namespace
}  // namespace omni
