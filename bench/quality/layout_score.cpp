#include "layout_score.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "octo_server/config/loader.hpp"
#include "octo_server/run/offline_run.hpp"
#include "sim/source.hpp"

namespace omni::quality {
namespace {

// A mapped point this close to the radar's path line is on the path: both mirror images mark
// the same obstacle and its side is not judged (nor when both lie on one wall, across the path).
constexpr double kOnPathOffset_m = 0.06;
// A mapped point (or its mirror image) this close to an object's surface is attributed to it.
constexpr double kAttributeGate_m = 0.1;

double nearest_surface_m(const std::vector<TruthObject>& objects, const Vec2& p, std::size_t* index = nullptr) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const double d = distance_to_surface_xy(objects[i], p);
    if (d < best) {
      best = d;
      if (index) *index = i;
    }
  }
  return best;
}

// Judges the side of every mapped planar detection against the truth.
class SideJudge : public PipelineObserver {
 public:
  explicit SideJudge(const std::vector<SceneObject>& objects) : objects_(objects.begin(), objects.end()) {}
  void on_line(const RangeLine&) override {}
  void on_detection(const Detection& d, const std::optional<Vec3>& p_world) override {
    char line[256];
    if (!p_world) {  // rejected: listed without a position
      std::snprintf(line, sizeof line, "nan,nan,nan,%.4f,%.5f,%.5f,%.2f,%ld,nan,%.4f,%.4f,%.4f,%.4f\n", d.range_m,
                    d.ratio, d.ratio_sigma, d.snr_db, d.track_id, d.p_world_radar.x(), d.p_world_radar.y(),
                    d.v_dir_world.x(), d.v_dir_world.y());
      csv += line;
      return;
    }
    std::snprintf(line, sizeof line, "%.4f,%.4f,%.4f,%.4f,%.5f,%.5f,%.2f,%ld,%.4f,%.4f,%.4f,%.4f,%.4f\n", p_world->x(),
                  p_world->y(), p_world->z(), d.range_m, d.ratio, d.ratio_sigma, d.snr_db, d.track_id,
                  nearest_surface_m(objects_, p_world->head<2>()), d.p_world_radar.x(), d.p_world_radar.y(),
                  d.v_dir_world.x(), d.v_dir_world.y());
    csv += line;
    const Vec2 v = d.v_dir_world.head<2>();
    if (v.norm() < 1e-6) return;
    const Vec2 dir = v.normalized(), normal(-dir.y(), dir.x());
    const Vec2 p = p_world->head<2>(), origin = d.p_world_radar.head<2>();
    const double offset_m = (p - origin).dot(normal);
    if (std::abs(offset_m) < kOnPathOffset_m) return;
    const Vec2 mirror = p - 2.0 * offset_m * normal;
    std::size_t mapped_object = 0, mirror_object = 0;
    const double d_mapped = nearest_surface_m(objects_, p, &mapped_object);
    const double d_mirror = nearest_surface_m(objects_, mirror, &mirror_object);
    if (std::min(d_mapped, d_mirror) > kAttributeGate_m) return;
    // A wall across the path holds both mirror images: neither side is wrong.
    if (mapped_object == mirror_object && objects_[mapped_object].kind == ObjectKind::Wall &&
        std::max(d_mapped, d_mirror) <= kAttributeGate_m)
      return;
    ++judged;
    if (d_mapped <= d_mirror) ++right;
  }
  long judged = 0, right = 0;
  std::string csv = "x,y,z,range_m,ratio,ratio_sigma,snr_db,track,surface_distance_m,radar_x,radar_y,v_x,v_y\n";

 private:
  std::vector<TruthObject> objects_;
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

double median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::string config_file_for(LayoutGeometry geometry) {
  switch (geometry) {
    case LayoutGeometry::Side:
      return "default.yaml";
    case LayoutGeometry::Forward:
      return "forward.yaml";
    case LayoutGeometry::Ring:
      return "demo_drone.yaml";
    case LayoutGeometry::TwoSensor:
      return "demo_two_sensor.yaml";
  }
  return "";
}

LayoutScore score_layout(LayoutGeometry geometry, std::uint64_t seed, const std::string& config_dir,
                         const std::vector<std::string>& overrides, Odometry odometry) {
  const std::string file = config_dir + "/" + config_file_for(geometry);
  AppConfig config = load_config(file, overrides);
  RandomLayout layout = random_layout(geometry, seed);
  if (odometry == Odometry::Exact) layout.scene.odometry_noise.reset();
  if (odometry == Odometry::HeadingDrift && layout.scene.odometry_noise)
    layout.scene.odometry_noise->translation_per_m = 0.0;
  // The pipeline is told the odometry it gets (doppler.odometry_noise_per_sqrt_m, the pass
  // alignment's heading walk), as a robot's configuration states its own; --set wins.
  auto overridden = [&](const std::string& key) {
    return std::any_of(overrides.begin(), overrides.end(),
                       [&](const std::string& o) { return o.rfind(key + "=", 0) == 0; });
  };
  const OdometryNoise noise = layout.scene.odometry_noise.value_or(OdometryNoise{0.0, 0.0});
  if (!overridden("doppler.odometry_noise_per_sqrt_m"))
    config.doppler.odometry_noise_per_sqrt_m = noise.translation_per_m;
  if (!overridden("geometry.pass_alignment_yaw_noise_deg_per_sqrt_m"))
    config.geometry.pass_alignment_yaw_noise_deg_per_sqrt_m = noise.yaw_deg_per_m;
  config.mount = layout.scene.radar_mounts.at(0);
  if (layout.scene.radar_mounts.size() > 1) config.mount2 = layout.scene.radar_mounts[1];
  config.sim.seed = seed;
  SideJudge judge(layout.scene.objects);
  SimSource source(layout.scene, config.radar, configured_mounts(config), config.sim, config.range_fft);
  RadarMap map(config.map);
  RunControls controls;
  controls.config_file = file;
  controls.observer = &judge;
  const RunResult run = run_offline(config, source, map, controls);

  LayoutScore s;
  s.geometry = geometry;
  s.seed = seed;
  s.resolution_m = config.map.resolution_m;
  s.mapped = run.report["counts"]["mapped"].get<long>();
  s.report = run.report;
  s.detections_csv = std::move(judge.csv);
  s.slice = run.slice;
  if (const GroundTruth* truth = source.truth()) s.truth = *truth;
  if (run.quality) {
    const Quality& q = *run.quality;
    s.f1 = q.f1;
    s.precision = q.precision;
    s.recall = q.recall;
    s.position_error_median_m = q.position_error_median_m;
    for (const ObjectQuality& o : q.objects) {
      if (o.n_truth_cells == 0) continue;
      ++s.objects_seen;
      if (o.found)
        ++s.objects_found;
      else
        s.missed.push_back(o.name);
    }
  }
  if (geometry == LayoutGeometry::Side || geometry == LayoutGeometry::Forward) {
    s.side_judged = judge.judged;
    s.side_right = judge.right;
  }
  return s;
}

Summary summarize(const std::vector<LayoutScore>& scores) {
  Summary out;
  out.layouts = static_cast<int>(scores.size());
  std::vector<double> f1, rec, prec, obj, side, pos;
  for (const LayoutScore& s : scores) {
    f1.push_back(s.f1);
    rec.push_back(s.recall);
    prec.push_back(s.precision);
    obj.push_back(s.object_recall());
    if (s.side_accuracy() >= 0.0) side.push_back(s.side_accuracy());
    if (s.position_error_median_m >= 0.0) pos.push_back(s.position_error_median_m);
  }
  auto worst = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end()); };
  out.f1_mean = mean(f1);
  out.f1_worst = worst(f1);
  out.recall_mean = mean(rec);
  out.recall_worst = worst(rec);
  out.precision_mean = mean(prec);
  out.precision_worst = worst(prec);
  out.object_recall_mean = mean(obj);
  out.object_recall_worst = worst(obj);
  out.side_mean = side.empty() ? -1.0 : mean(side);
  out.side_worst = side.empty() ? -1.0 : worst(side);
  out.position_error_median_m = median(pos);
  out.position_error_worst_m = pos.empty() ? -1.0 : *std::max_element(pos.begin(), pos.end());
  return out;
}

std::string slice_picture_ppm(const LayoutScore& score) {
  const SliceGrid& g = score.slice;
  constexpr int kScale = 4;
  const int w = g.width * kScale, h = g.height * kScale;
  std::string img(static_cast<std::size_t>(3 * w * h), '\0');
  auto put = [&](int ix, int iy, unsigned char r, unsigned char gr, unsigned char b, bool whole) {
    if (ix < 0 || iy < 0 || ix >= g.width || iy >= g.height) return;
    for (int dy = whole ? 0 : 1; dy < (whole ? kScale : kScale - 1); ++dy)
      for (int dx = whole ? 0 : 1; dx < (whole ? kScale : kScale - 1); ++dx) {
        const std::size_t row = static_cast<std::size_t>(h - 1 - (iy * kScale + dy));
        const std::size_t i = 3 * (row * static_cast<std::size_t>(w) + static_cast<std::size_t>(ix * kScale + dx));
        img[i] = static_cast<char>(r);
        img[i + 1] = static_cast<char>(gr);
        img[i + 2] = static_cast<char>(b);
      }
  };
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) {
      const int8_t v = g.at(ix, iy);
      const unsigned char c = v == SliceGrid::kOccupied ? 0 : v == SliceGrid::kFree ? 255 : 170;
      put(ix, iy, c, c, c, true);
    }
  auto cell_of = [&](const Vec2& p, int& ix, int& iy) {
    ix = static_cast<int>(std::floor((p.x() - g.origin_x_m) / g.resolution_m));
    iy = static_cast<int>(std::floor((p.y() - g.origin_y_m) / g.resolution_m));
  };
  int ix = 0, iy = 0;
  for (const Vec2& p : score.truth.seen_surface_xy) {
    cell_of(p, ix, iy);
    put(ix, iy, 230, 0, 0, false);
  }
  for (const Iso3& T : score.truth.radar_path) {
    cell_of(T.translation().head<2>(), ix, iy);
    put(ix, iy, 0, 0, 230, false);
  }
  return "P6\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n" + img;
}

std::string table_header() {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-13s %7s  %-14s %-14s %-14s %-14s %-14s %-14s", "geometry", "layouts", "F1 [worst]",
                "recall", "precision", "object_recall", "side", "pos_err_m");
  return buf;
}

std::string table_row(LayoutGeometry geometry, const Summary& s) {
  auto cell = [](double m, double w) {
    if (m < 0.0) return std::string("-");
    char b[32];
    std::snprintf(b, sizeof b, "%.3f [%.3f]", m, w);
    return std::string(b);
  };
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-13s %7d  %-14s %-14s %-14s %-14s %-14s %-14s",
                std::string(layout_geometry_name(geometry)).c_str(), s.layouts, cell(s.f1_mean, s.f1_worst).c_str(),
                cell(s.recall_mean, s.recall_worst).c_str(), cell(s.precision_mean, s.precision_worst).c_str(),
                cell(s.object_recall_mean, s.object_recall_worst).c_str(), cell(s.side_mean, s.side_worst).c_str(),
                cell(s.position_error_median_m, s.position_error_worst_m).c_str());
  return buf;
}

}  // namespace omni::quality
