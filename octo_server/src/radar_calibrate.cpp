// radar_calibrate: derives the angle-sensitivity table f_a (thesis 4.7.5) from a turn on the
// spot past a strong reflector, recorded or simulated, and writes it as configuration YAML.
//   radar_calibrate --config FILE --source URI --range MIN:MAX [--bins 60] [--out FILE.yaml]
// Exit status: 0 done, 2 bad usage or configuration, 1 failure at run time.

#include <CLI/CLI.hpp>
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
    std::vector<omni::CalibrationSample> samples;
    while (auto f = source->next()) {
      const int lo = static_cast<int>(std::floor(r_min / f->profile.bin_m));
      const int hi = static_cast<int>(std::ceil(r_max / f->profile.bin_m));
      const omni::Iso3 T = f->T_world_base * T_base_radar;
      const omni::Vec3 boresight = T.rotation() * omni::Vec3::UnitX();
      samples.push_back({std::atan2(boresight.y(), boresight.x()),
                         window_sum(f->profile.rx1_up, f->profile.rx1_down, lo, hi),
                         window_sum(f->profile.rx2_up, f->profile.rx2_down, lo, hi)});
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
