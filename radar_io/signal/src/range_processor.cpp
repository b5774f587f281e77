#include "radar_io/signal/range_processor.hpp"

#include <algorithm>
#include <optional>

#include "radar_io/core/range_axis.hpp"
#include "radar_io/signal/option_keys.hpp"
#include "radar_io/signal/range_fft_fast.hpp"
#include "radar_io/signal/range_fft_full.hpp"

namespace omni {

struct RangeProcessor::Plan {
  double bin_m = 0.0;
  std::optional<FastRangeFft> fast;
  std::optional<FullRangeFft> full;
  SweepSamples samples;  // scratch of the full path
};

RangeProcessor::RangeProcessor(const RadarParams& params, const RangeFftOptions& options)
    : params_(params), options_(options), decoder_(params.sample_rate_hz) {
  validate(options_);  // names radar.range_fft_simd when it asks for a path this CPU lacks
}

RangeProcessor::~RangeProcessor() = default;
RangeProcessor::RangeProcessor(RangeProcessor&&) noexcept = default;
RangeProcessor& RangeProcessor::operator=(RangeProcessor&&) noexcept = default;

RangeFftMode RangeProcessor::mode_for(long samples_per_half, int n_bins) const {
  if (options_.mode == RangeFftMode::Fast && FastRangeFft::applicable(samples_per_half, n_bins))
    return RangeFftMode::Fast;
  return RangeFftMode::Full;
}

RangeProcessor::Plan& RangeProcessor::plan_for(const EchoLayout& layout) {
  const long n_half = layout.samples_per_half;
  const double bin_m = range_bin_m(params_, n_half, layout.t_sweep_s);
  const int n_bins = std::min(range_bin_count(params_.max_range_m, bin_m), static_cast<int>(n_half / 2));
  std::unique_ptr<Plan>& plan = plans_[{n_half, n_bins}];
  if (!plan) {
    plan = std::make_unique<Plan>();
    if (mode_for(n_half, n_bins) == RangeFftMode::Fast)
      plan->fast.emplace(n_half, n_bins, options_.simd);
    else
      plan->full.emplace(n_half, n_bins);
  }
  plan->bin_m = bin_m;  // t_sweep may differ in the last digits between messages of one N_r
  return *plan;
}

void RangeProcessor::sweep_profile(const RadarEcho& echo, const EchoLayout& layout, int sweep, RangeProfile& out) {
  Plan& plan = plan_for(layout);
  out.bin_m = plan.bin_m;
  if (plan.fast) {
    plan.fast->transform(echo.packed_echo, layout.total_samples(), layout.sweep_start(sweep), out);
  } else {
    decode_sweep(echo, layout, sweep, plan.samples);
    plan.full->transform(plan.samples, out);
  }
}

int RangeProcessor::process(const RadarEcho& echo, std::vector<SweepProfile>& out) {
  const std::optional<EchoLayout> layout = decoder_.accept(echo);
  if (!layout) return 0;
  for (int j = 0; j < layout->n_sweeps; ++j) {
    SweepProfile& p = out.emplace_back();
    p.stamp_s = layout->sweep_stamp_s(j);
    sweep_profile(echo, *layout, j, p.profile);
  }
  return layout->n_sweeps;
}

}  // namespace omni
