// radar_bench: speed figures of the project, one `key=value` per line on stdout.
//   radar_bench            all figures
//   radar_bench KEY...     only those (unknown keys: exit 2)
// Times are the benchmark thread's CPU time (best of 3 runs), so a loaded machine does not
// skew them. Figures named *_ratio divide by a baseline measured in the same run (memcpy of the
// packed bytes; the same frames mapped with free space off; one thread), since absolute figures
// move by about 30 % between runs on a shared machine. RADAR_BENCH_MIN_TIME_S sets the minimum length of one run
// (default 0.3 s).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "bench_figures.hpp"

namespace omni::bench {

double min_seconds() {
  const char* env = std::getenv("RADAR_BENCH_MIN_TIME_S");
  const double v = env ? std::atof(env) : 0.0;
  return v > 0.0 ? v : 0.3;
}

namespace {
// CPU time of this thread: time the work actually ran, so that other processes competing for
// the cores do not count against it ("on one core").
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

double seconds_per_call(const std::function<void()>& work, int repeats) {
  work();  // warm caches and plans
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    long calls = 0;
    const double t0 = thread_cpu_s();
    double elapsed = 0.0;
    do {
      work();
      ++calls;
      elapsed = thread_cpu_s() - t0;
    } while (elapsed < min_seconds());
    best = std::min(best, elapsed / static_cast<double>(calls));
  }
  return best;
}

// The list: one line per figure.
const std::vector<Figure>& figures() {
  static const std::vector<Figure> list = {
      {"raw_decode_sweeps_per_s", raw_decode_sweeps_per_s},
      {"range_fast_sweeps_per_s", range_fast_sweeps_per_s},
      {"range_full_sweeps_per_s", range_full_sweeps_per_s},
      {"range_fast_short_sweeps_per_s", range_fast_short_sweeps_per_s},
      {"range_full_short_sweeps_per_s", range_full_short_sweeps_per_s},
      {"fast_vs_full_ratio", fast_vs_full_ratio},
      {"realtime_factor", realtime_factor},
      {"memcpy_ratio", memcpy_ratio},
      {"ring3d_updates_per_s", ring3d_updates_per_s},
      {"free_space_updates_per_s", free_space_updates_per_s},
      {"free_space_cost_ratio_default", free_space_cost_ratio_default},
      {"free_space_cost_ratio_forward", free_space_cost_ratio_forward},
      {"free_space_cost_ratio_demo_drone", free_space_cost_ratio_demo_drone},
      {"free_space_cost_ratio_demo_two_sensor", free_space_cost_ratio_demo_two_sensor},
      {"bag_realtime_factor", bag_realtime_factor},
      {"bag_realtime_factor_wall", bag_realtime_factor_wall},
      {"bag_realtime_factor_1thread", bag_realtime_factor_1thread},
      {"bag_threads_ratio", bag_threads_ratio},
      {"bag_cpu_realtime_factor", bag_cpu_realtime_factor},
      {"bag_free_space_cost_ratio", bag_free_space_cost_ratio},
      {"live_latency_p50_ms", live_latency_p50_ms},
      {"live_latency_p99_ms", live_latency_p99_ms},
      {"live_max_sweeps_per_s", live_max_sweeps_per_s},
      {"live_cpu_sweeps_per_s_at_10x", live_cpu_sweeps_per_s_at_10x},
      {"live_mapping_only_sweeps_per_s", live_mapping_only_sweeps_per_s},
  };
  return list;
}

}  // namespace omni::bench

int main(int argc, char** argv) {
  using omni::bench::figures;
  std::vector<std::string> wanted(argv + 1, argv + argc);
  if (wanted.size() == 1 && (wanted[0] == "--version" || wanted[0] == "--help")) {
    if (wanted[0] == "--version") {
      std::printf("radar_bench %s\n", OMNI_VERSION);
    } else {
      std::printf("radar_bench [KEY...]: speed figures, one key=value per line; keys:");
      for (const auto& f : figures()) std::printf(" %s", f.key.c_str());
      std::printf("\n");
    }
    return 0;
  }
  for (const std::string& key : wanted) {
    bool known = false;
    for (const auto& f : figures()) known = known || f.key == key;
    if (!known) {
      std::fprintf(stderr, "radar_bench: unknown figure '%s'; known:", key.c_str());
      for (const auto& f : figures()) std::fprintf(stderr, " %s", f.key.c_str());
      std::fprintf(stderr, "\n");
      return 2;
    }
  }
  for (const auto& f : figures()) {
    if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), f.key) == wanted.end()) continue;
    std::printf("%s=%.6g\n", f.key.c_str(), f.measure());
    std::fflush(stdout);
  }
  return 0;
}
