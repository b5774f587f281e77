// radar_calibrate: derives the angle-sensitivity table f_a (thesis 4.7.5) from a turn on the
// spot past a strong reflector, recorded or simulated, and writes it as configuration YAML.
//   radar_calibrate --config FILE --source URI --range MIN:MAX [--bins 60] [--out FILE.yaml]
// Exit status: 0 done, 2 bad usage or configuration, 1 failure at run time.

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include "doppler/compensation.hpp"
#include "doppler/reflector_fit.hpp"
#include "octo_server/config/loader.hpp"
#include "octo_server/export/atomic_file.hpp"
#include "octo_server/run/source_factory.hpp"
#include "program.hpp"

namespace {

// Sum of the mean up/down magnitude of one receiver over [lo, hi) bins.
double window_sum(const std::vector<omni::cfloat>& up, const std::vector<omni::cfloat>& down, int lo, int hi) {
  double s = 0.0;
  for (int k = lo; k < hi && k < static_cast<int>(up.size()); ++k)
    s += 0.5 * (std::abs(up[static_cast<std::size_t>(k)]) + std::abs(down[static_cast<std::size_t>(k)]));
  return s;
}

// One sweep of the turn: the reflector's sighting and the window sums per receiver.
struct TurnSweep {
  omni::ReflectorSighting sighting;
  double s_rx1, s_rx2;
};

double wrap(double a) {
  return std::remainder(a, 2.0 * M_PI);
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
  app.add_option("--source", source_uri, "recording or scene of the turn, e.g. sim:config/scenes/calibration_turn.yaml")
      ->required();
  app.add_option("--range", range_text, "range window holding the reflector, MIN:MAX in metres")->required();
  app.add_option("--bins", n_bins, "orientation bins over 360 deg")->check(CLI::Range(4, 3600));
  app.add_option("--out", out_file, "write the table here (YAML); default: standard output");
  omni::app::add_version_flag(app, "radar_calibrate");
  if (const auto rc = omni::app::parse(app, argc, argv)) return *rc;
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
      const int hi =
          std::min(static_cast<int>(std::ceil(r_max / f->profile.bin_m)), static_cast<int>(f->profile.rx1_up.size()));
      if (hi <= lo) continue;
      const omni::Iso3 T = f->T_world_base * T_base_radar;
      const omni::Vec3 boresight = T.rotation() * omni::Vec3::UnitX();
      TurnSweep s{{T.translation().head<2>(), std::atan2(boresight.y(), boresight.x()), 0.0, 0.0},
                  window_sum(f->profile.rx1_up, f->profile.rx1_down, lo, hi),
                  window_sum(f->profile.rx2_up, f->profile.rx2_down, lo, hi)};
      for (int k = lo; k < hi; ++k) {
        const double m = window_sum(f->profile.rx1_up, f->profile.rx1_down, k, k + 1);
        if (m > s.sighting.peak) s.sighting.peak = m, s.sighting.range_m = k * f->profile.bin_m;
      }
      sweeps.push_back(s);
    }
    if (sweeps.empty()) {
      std::cerr << "radar_calibrate: " << source_uri << ": no sweeps\n";
      return 1;
    }
    // Each sweep's sample sits at the reflector's true azimuth in the sensor frame, its
    // magnitudes scaled to a common range (a point reflector's echo falls as 1 / R^2).
    std::vector<omni::ReflectorSighting> sightings;
    for (const TurnSweep& s : sweeps) sightings.push_back(s.sighting);
    const omni::Vec2 reflector = omni::locate_reflector(sightings);
    std::vector<double> ranges;
    for (const TurnSweep& s : sweeps) ranges.push_back((reflector - s.sighting.p_xy_world).norm());
    std::vector<double> sorted = ranges;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
    const double r_ref = sorted[sorted.size() / 2];
    std::vector<omni::CalibrationSample> samples;
    for (std::size_t i = 0; i < sweeps.size(); ++i) {
      const TurnSweep& s = sweeps[i];
      const omni::Vec2 d = reflector - s.sighting.p_xy_world;
      const double scale = (ranges[i] / r_ref) * (ranges[i] / r_ref);
      samples.push_back({wrap(std::atan2(d.y(), d.x()) - s.sighting.boresight_rad), scale * s.s_rx1, scale * s.s_rx2});
    }
    const omni::AngleCompensation table = omni::calibrate_angle_table(samples, n_bins);
    if (table.azimuth_deg.empty()) {
      std::cerr << "radar_calibrate: " << source_uri << ": no echo in the range window " << range_text << "\n";
      return 1;
    }
    const std::string yaml = table_yaml(table);
    if (out_file.empty())
      std::cout << yaml;
    else
      omni::write_file_atomically(out_file, yaml);
    std::cerr << "radar_calibrate: " << samples.size() << " sweeps, " << table.azimuth_deg.size()
              << " orientation bins\n";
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
