// radar_quality: the random-scene quality benchmark (bench/quality/layout_score.hpp).
//   radar_quality [--layouts N] [--first-seed S] [--geometry G[,G...]] [--config-dir DIR]
//                 [--set KEY=VALUE ...] [--jobs J] [--verbose] [--dump DIR] [--no-drift | --heading-drift]
// draws N seeded layouts (seeds S .. S+N-1, default 1 .. 20) per geometry (side2d, forward2d,
// ring3d, two_sensor3d; default all), maps each with DIR/<its configuration> (default: the
// source tree's config/) and prints per geometry mean [worst] of F1, recall, precision, object
// recall, side accuracy and position error. --verbose adds one line per layout; --dump writes
// every layout's scene YAML, its run's report and a picture of its slice (PPM) and its mapped detections (CSV) into
// DIR;
// --no-drift maps the same layouts with exact odometry (what the drift costs); --heading-drift
// keeps only the heading's random walk (exact distances: what a wheel odometry's heading does)
// (map one again with octo_server --source sim:FILE). Exit status: 0 done, 2 bad usage, 1 a layout failed to map.
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "quality/layout_score.hpp"

namespace {

using omni::LayoutGeometry;

constexpr LayoutGeometry kAll[] = {LayoutGeometry::Side, LayoutGeometry::Forward, LayoutGeometry::Ring,
                                   LayoutGeometry::TwoSensor};

int usage(const char* why) {
  if (why) std::fprintf(stderr, "radar_quality: %s\n", why);
  std::fprintf(stderr,
               "usage: radar_quality [--layouts N] [--first-seed S] [--geometry side2d,forward2d,ring3d,two_sensor3d]\n"
               "                     [--config-dir DIR] [--set KEY=VALUE ...] [--jobs J] [--verbose] [--dump DIR]\n"
               "                     [--no-drift | --heading-drift]\n");
  return 2;
}

bool parse_geometries(const std::string& list, std::vector<LayoutGeometry>& out) {
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = list.find(',', start);
    const std::string name = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    bool known = false;
    for (LayoutGeometry g : kAll)
      if (omni::layout_geometry_name(g) == name) {
        out.push_back(g);
        known = true;
      }
    if (!known) return false;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return !out.empty();
}

}  // namespace

int main(int argc, char** argv) {
  int layouts = 20, jobs = 1;
  long first_seed = 1;
  bool verbose = false;
  omni::quality::Odometry odometry = omni::quality::Odometry::Drift;
  std::string config_dir = std::string(OMNI_SOURCE_DIR) + "/config", dump_dir;
  std::vector<LayoutGeometry> geometries;
  std::vector<std::string> overrides;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    if (a == "--version") {
      std::printf("radar_quality %s\n", OMNI_VERSION);
      return 0;
    } else if (a == "--help") {
      usage(nullptr);
      return 0;
    } else if (a == "--verbose") {
      verbose = true;
    } else if (a == "--no-drift") {
      odometry = omni::quality::Odometry::Exact;
    } else if (a == "--heading-drift") {
      odometry = omni::quality::Odometry::HeadingDrift;
    } else if (a == "--layouts" || a == "--first-seed" || a == "--jobs") {
      const char* v = value();
      char* end = nullptr;
      const long n = v ? std::strtol(v, &end, 10) : 0;
      if (!v || *end != '\0' || n < (a == "--first-seed" ? 0 : 1)) return usage((a + " needs a number").c_str());
      if (a == "--layouts") layouts = static_cast<int>(n);
      if (a == "--jobs") jobs = static_cast<int>(n);
      if (a == "--first-seed") first_seed = n;
    } else if (a == "--geometry") {
      const char* v = value();
      if (!v || !parse_geometries(v, geometries)) return usage("--geometry: a comma-separated list of geometry names");
    } else if (a == "--config-dir" || a == "--dump") {
      const char* v = value();
      if (!v) return usage((a + " needs a directory").c_str());
      (a == "--dump" ? dump_dir : config_dir) = v;
    } else if (a == "--set") {
      const char* v = value();
      if (!v) return usage("--set needs KEY=VALUE");
      overrides.emplace_back(v);
    } else {
      return usage(("unknown argument '" + a + "'").c_str());
    }
  }
  if (geometries.empty()) geometries.assign(std::begin(kAll), std::end(kAll));

  struct Job {
    LayoutGeometry geometry;
    std::uint64_t seed;
  };
  std::vector<Job> work;
  for (LayoutGeometry g : geometries)
    for (int k = 0; k < layouts; ++k) work.push_back({g, static_cast<std::uint64_t>(first_seed + k)});
  std::vector<omni::quality::LayoutScore> scores(work.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex print;
  auto worker = [&] {
    for (std::size_t i = next++; i < work.size() && !failed; i = next++) {
      try {
        if (!dump_dir.empty()) {
          const omni::RandomLayout l = omni::random_layout(work[i].geometry, work[i].seed);
          std::ofstream(dump_dir + "/" + l.scene.name + ".yaml") << l.yaml;
        }
        scores[i] = omni::quality::score_layout(work[i].geometry, work[i].seed, config_dir, overrides, odometry);
        if (!dump_dir.empty()) {
          const omni::RandomLayout l = omni::random_layout(work[i].geometry, work[i].seed);
          std::ofstream(dump_dir + "/" + l.scene.name + "_report.json") << scores[i].report.dump(2) << "\n";
          std::ofstream(dump_dir + "/" + l.scene.name + "_slice.ppm", std::ios::binary)
              << omni::quality::slice_picture_ppm(scores[i]);
          std::ofstream(dump_dir + "/" + l.scene.name + "_detections.csv") << scores[i].detections_csv;
        }
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(print);
        std::fprintf(stderr, "radar_quality: %s seed %llu: %s\n",
                     std::string(omni::layout_geometry_name(work[i].geometry)).c_str(),
                     static_cast<unsigned long long>(work[i].seed), e.what());
        failed = true;
        return;
      }
      if (verbose) {
        const auto& s = scores[i];
        std::string missed;
        for (const std::string& m : s.missed) missed += " " + m;
        std::lock_guard<std::mutex> lock(print);
        std::printf(
            "%-13s seed %3llu  F1 %.3f  P %.3f  R %.3f  objects %d/%d  side %ld/%ld  pos_err %.3f  mapped %ld%s%s\n",
            std::string(omni::layout_geometry_name(s.geometry)).c_str(), static_cast<unsigned long long>(s.seed), s.f1,
            s.precision, s.recall, s.objects_found, s.objects_seen, s.side_right, s.side_judged,
            s.position_error_median_m, s.mapped, missed.empty() ? "" : "  missed:", missed.c_str());
        std::fflush(stdout);
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < jobs; ++t) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  if (failed) return 1;

  std::printf("%s\n", omni::quality::table_header().c_str());
  for (LayoutGeometry g : geometries) {
    std::vector<omni::quality::LayoutScore> mine;
    for (std::size_t i = 0; i < work.size(); ++i)
      if (work[i].geometry == g) mine.push_back(scores[i]);
    std::printf("%s\n", omni::quality::table_row(g, omni::quality::summarize(mine)).c_str());
  }
  return 0;
}
