#pragma once
// radar_bench's figures: each is one function returning one number, listed in radar_bench.cpp
// and printed as `key=value`. Add a figure by writing its function (its own file is fine) and
// one line in the list.

#include <chrono>
#include <functional>
#include <string>

namespace omni::bench {

struct Figure {
  std::string key;
  std::function<double()> measure;
};

// Seconds of this thread's CPU time per call of `work`: the best of `repeats` runs, each
// calling it for at least min_seconds() of CPU time.
double seconds_per_call(const std::function<void()>& work, int repeats = 3);

// Minimum duration of one timing run (RADAR_BENCH_MIN_TIME_S, default 0.3 s).
double min_seconds();

// The raw-chain figures (raw_chain_figures.cpp).
double raw_decode_sweeps_per_s();
double range_fast_sweeps_per_s();
double range_full_sweeps_per_s();
double range_fast_short_sweeps_per_s();
double range_full_short_sweeps_per_s();
double fast_vs_full_ratio();
double realtime_factor();
double memcpy_ratio();

// The reprojection-geometry figures (geometry_figures.cpp).
double ring3d_updates_per_s();
double free_space_updates_per_s();

// The bag figures (bag_figures.cpp): seconds of data mapped per second on two threads
// (offline.threads; CPU of the busier thread, and wall) and on one, their ratio, per CPU second
// of one plain loop; free space's cost.
double bag_realtime_factor();
double bag_realtime_factor_wall();
double bag_realtime_factor_1thread();
double bag_threads_ratio();
double bag_cpu_realtime_factor();
double bag_free_space_cost_ratio();

// Free space's cost per shipped scene: CPU time mapping its frames with it over without it
// (mapping_figures.cpp).
double free_space_cost_ratio_default();
double free_space_cost_ratio_forward();
double free_space_cost_ratio_demo_drone();
double free_space_cost_ratio_demo_two_sensor();

// The live-server figures (live_figures.cpp).
double live_latency_p50_ms();
double live_latency_p99_ms();
double live_max_sweeps_per_s();
double live_cpu_sweeps_per_s_at_10x();
double live_mapping_only_sweeps_per_s();

}  // namespace omni::bench
