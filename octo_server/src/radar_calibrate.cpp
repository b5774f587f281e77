// radar_calibrate: derives the angle-sensitivity table f_a (thesis 4.7.5) from a turn on the
// spot past a strong reflector, recorded or simulated, and writes it as configuration YAML.
//   radar_calibrate --config FILE --source URI --range MIN:MAX [--bins 60] [--out FILE.yaml]
// Exit status: 0 done, 2 bad usage or configuration, 1 failure at run time.

#include <CLI/CLI.hpp>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include "doppler/compensation.hpp"
#include "octo_server/atomic_file.hpp"
#include "octo_server/config_loader.hpp"
#include "octo_server/source_factory.hpp"

namespace {

// Sum of the mean up/down magnitude of one receiver over [lo, hi) bins.
double window_sum(const std::vector<omni::cfloat>& up, const std::vector<omni::cfloat>& down, int lo, int hi) {
  double s = 0.0;
  for (int k = lo; k < hi && k < static_cast<int>(up.size()); ++k)
    s += 0.5 * (std::abs(up[static_cast<std::size_t>(k)]) + std::abs(down[static_cast<std::size_t>(k)]));
  return s;
}

// One sweep of the turn: where the radar was, where it looked, and the reflector's echo.
struct TurnSweep {
  omni::Vec2 p_xy;       // radar position (world)
  double boresight_rad;  // boresight heading (world)
  double range_m;        // range of the strongest bin in the window
  double peak;           // its magnitude
  double s_rx1, s_rx2;   // window sums per receiver
};

double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

// The reflector's position: least squares |p - p_k| = R_k over the sweeps of the main lobe
// (Gauss-Newton from the strongest sweep's line of sight). The radar sits on a lever arm, so
// its positions circle the rotation centre and the ranges trilaterate the reflector; without a
// lever arm (radar on the axis) the line of sight of the strongest sweep is kept.
omni::Vec2 locate_reflector(const std::vector<TurnSweep>& sweeps) {
  const auto strongest = std::max_element(sweeps.begin(), sweeps.end(),
                                          [](const TurnSweep& a, const TurnSweep& b) { return a.peak < b.peak; });
  omni::Vec2 p = strongest->p_xy + strongest->range_m * omni::Vec2(std::cos(strongest->boresight_rad),
                                                                   std::sin(strongest->boresight_rad));
  std::vector<const TurnSweep*> lobe;
  for (const TurnSweep& s : sweeps)
    if (s.peak >= 0.5 * strongest->peak) lobe.push_back(&s);
  for (int it = 0; it < 20; ++it) {
    Eigen::Matrix2d JtJ = Eigen::Matrix2d::Zero();
    omni::Vec2 Jtr = omni::Vec2::Zero();
    for (const TurnSweep* s : lobe) {
      const omni::Vec2 d = p - s->p_xy;
      const double n = d.norm();
      if (n < 1e-9) continue;
      const omni::Vec2 g = d / n;
      JtJ += g * g.transpose();
      Jtr += g * (n - s->range_m);
    }
    // The ranges pin the reflector only along the lines of sight; the spread of the radar's
    // positions across them decides whether the other direction is observable.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(JtJ);
    if (eig.eigenvalues()(0) < 1e-3 * std::max(1e-12, eig.eigenvalues()(1))) break;
    const omni::Vec2 step = JtJ.ldlt().solve(Jtr);
    p -= step;
    if (step.norm() < 1e-7) break;
  }
  return p;
}

std::string table_yaml(const omni::AngleCompensation& t) {
  std::ostringstream out;
  out << "# Angle-sensitivity compensation from radar_calibrate (thesis 4.7.5); merge into a config.\n"
      << "doppler:\n  angle_compensation:\n    azimuth_deg: [";
  for (std::size_t i = 0; i < t.azimuth_deg.size(); ++i) out << (i ? ", " : "") << t.azimuth_deg[i];
  out << "]\n    factor: [";
  for (std::size_t i = 0; i < t.factor.size(); ++i) out << (i ? ", " : "") << t.factor[i];
  out << "]\n";
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"radar_calibrate: angle-sensitivity table from a turn on the spot past a reflector"};
  std::string config_file, source_uri, range_text, out_file;
  int n_bins = 60;
  app.add_option("--config", config_file, "YAML configuration (mount, radar constants)")->required();
  app.add_option("--source", source_uri, "recording or scene of the turn, e.g. sim:config/scenes/calibration_turn.yaml")->required();
  app.add_option("--range", range_text, "range window holding the reflector, MIN:MAX in metres")->required();
  app.add_option("--bins", n_bins, "orientation bins over 360 deg")->check(CLI::Range(4, 3600));
  app.add_option("--out", out_file, "write the table here (YAML); default: standard output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  double r_min = 0.0, r_max = 0.0;
  char colon = 0;
  std::istringstream in(range_text);
  if (!(in >> r_min >> colon >> r_max) || colon != ':' || !(r_min >= 0.0 && r_max > r_min)) {
    std::cerr << "radar_calibrate: --range: expected MIN:MAX with 0 <= MIN < MAX, got '" << range_text << "'\n";
    return 2;
  }
  try {
    const omni::AppConfig config = omni::load_config(config_file, {"source.uri=" + source_uri});
    auto source = omni::open_source(config.source_uri, config);
    const omni::Iso3 T_base_radar = config.mount.T_base_radar();
    std::vector<TurnSweep> sweeps;
    while (auto f = source->next()) {
      const int lo = static_cast<int>(std::floor(r_min / f->profile.bin_m));
      const int hi = std::min(static_cast<int>(std::ceil(r_max / f->profile.bin_m)),
                              static_cast<int>(f->profile.rx1_up.size()));
      if (hi <= lo) continue;
      const omni::Iso3 T = f->T_world_base * T_base_radar;
      const omni::Vec3 boresight = T.rotation() * omni::Vec3::UnitX();
      TurnSweep s{T.translation().head<2>(), std::atan2(boresight.y(), boresight.x()), 0.0, 0.0,
                  window_sum(f->profile.rx1_up, f->profile.rx1_down, lo, hi),
                  window_sum(f->profile.rx2_up, f->profile.rx2_down, lo, hi)};
      for (int k = lo; k < hi; ++k) {
        const double m = window_sum(f->profile.rx1_up, f->profile.rx1_down, k, k + 1);
        if (m > s.peak) s.peak = m, s.range_m = k * f->profile.bin_m;
      }
      sweeps.push_back(s);
    }
    if (sweeps.empty()) {
      std::cerr << "radar_calibrate: " << source_uri << ": no sweeps\n";
      return 1;
    }
    // Each sweep's sample sits at the reflector's true azimuth in the sensor frame, its
    // magnitudes scaled to a common range (a point reflector's echo falls as 1 / R^2).
    const omni::Vec2 reflector = locate_reflector(sweeps);
    std::vector<double> ranges;
    for (const TurnSweep& s : sweeps) ranges.push_back((reflector - s.p_xy).norm());
    std::vector<double> sorted = ranges;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
    const double r_ref = sorted[sorted.size() / 2];
    std::vector<omni::CalibrationSample> samples;
    for (std::size_t i = 0; i < sweeps.size(); ++i) {
      const TurnSweep& s = sweeps[i];
      const omni::Vec2 d = reflector - s.p_xy;
      const double scale = (ranges[i] / r_ref) * (ranges[i] / r_ref);
      samples.push_back({wrap(std::atan2(d.y(), d.x()) - s.boresight_rad), scale * s.s_rx1, scale * s.s_rx2});
    }
    const omni::AngleCompensation table = omni::calibrate_angle_table(samples, n_bins);
    if (table.azimuth_deg.empty()) {
      std::cerr << "radar_calibrate: " << source_uri << ": no echo in the range window " << range_text << "\n";
      return 1;
    }
    const std::string yaml = table_yaml(table);
    if (out_file.empty()) std::cout << yaml;
    else omni::write_file_atomically(out_file, yaml);
    std::cerr << "radar_calibrate: " << samples.size() << " sweeps, " << table.azimuth_deg.size() << " orientation bins\n";
  } catch (const omni::ConfigError& e) {
    std::cerr << "radar_calibrate: " << e.what() << "\n";
    return 2;
  } catch (const omni::SourceError& e) {
    std::cerr << "radar_calibrate: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "radar_calibrate: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
