#pragma once
// RadarEcho messages -> range profiles per sweep: the decoder (radar_io/signal/echo_decoder.hpp) and one of the
// two range transforms, chosen by the configuration key radar.range_fft.

#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "radar_io/core/radar_echo.hpp"
#include "radar_io/core/types.hpp"
#include "radar_io/signal/echo_decoder.hpp"
#include "radar_io/signal/simd_path.hpp"

namespace omni {

// fast: decimate the packed bits, short FFT (radar_io/signal/range_fft_fast.hpp), the default;
// full: unpack to volts, full-length FFT per half (radar_io/signal/range_fft_full.hpp), the reference.
enum class RangeFftMode { Fast, Full };

// Options of the range transform (configuration key radar.range_fft), beside RadarParams.
struct RangeFftOptions {
  RangeFftMode mode = RangeFftMode::Fast;
  // Instruction-set path of the fast transform's inner loops (radar.range_fft_simd;
  // radar_io/signal/simd_path.hpp): auto picks the best this CPU runs.
  SimdPath simd = SimdPath::Auto;
};

// One sweep's profile with the stamp of its start (message stamp + j t_sweep).
struct SweepProfile {
  double stamp_s = 0.0;
  RangeProfile profile;
};

class RangeProcessor {
 public:
  // Throws std::invalid_argument naming radar.range_fft_simd for a path this CPU cannot run.
  RangeProcessor(const RadarParams& params, const RangeFftOptions& options);
  ~RangeProcessor();
  RangeProcessor(RangeProcessor&&) noexcept;
  RangeProcessor& operator=(RangeProcessor&&) noexcept;

  // Appends the profiles of every sweep of `echo` to `out`; bin_m follows the message's own
  // t_sweep (radar_io/core/range_axis.hpp), bins up to params.max_range_m. A message that breaks the layout of
  // docs/data-formats.md is counted (decoder().counts()) and adds nothing. Returns the number of profiles added.
  int process(const RadarEcho& echo, std::vector<SweepProfile>& out);

  // The profile of sweep `sweep` of a message whose layout decoder() accepted, into a
  // caller-owned profile (no allocation once its vectors are sized).
  void sweep_profile(const RadarEcho& echo, const EchoLayout& layout, int sweep, RangeProfile& out);

  EchoDecoder& decoder() { return decoder_; }
  const EchoDecoder& decoder() const { return decoder_; }
  // The transform that serves halves of samples_per_half samples with n_bins bins: Fast falls
  // back to Full when the band is too wide to decimate (FastRangeFft::applicable).
  RangeFftMode mode_for(long samples_per_half, int n_bins) const;
  const RangeFftOptions& options() const { return options_; }

 private:
  struct Plan;
  Plan& plan_for(const EchoLayout& layout);

  RadarParams params_;
  RangeFftOptions options_;
  EchoDecoder decoder_;
  std::map<std::pair<long, int>, std::unique_ptr<Plan>> plans_;  // by (N_r, n_bins)
};

}  // namespace omni
