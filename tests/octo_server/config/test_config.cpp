// Configuration loader: shipped configs, contract keys, strict errors, overrides, source paths.
#include <gtest/gtest.h>

#include <unistd.h>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "octo_server/config/loader.hpp"

namespace omni {
namespace {

namespace fs = std::filesystem;

const fs::path kRepo = OMNI_SOURCE_DIR;

// A fresh directory under the system temp dir, removed with its files at scope exit.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = fs::temp_directory_path() /
            ("omni_config_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  // Writes `text` to NAME inside the directory and returns its path.
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p) << text;
    return p;
  }

 private:
  fs::path path_;
};

// load_config must throw a ConfigError whose message holds the file name and every part.
void expect_error(const fs::path& file, const std::vector<std::string>& overrides,
                  const std::vector<std::string>& parts) {
  try {
    load_config(file, overrides);
    ADD_FAILURE() << "no ConfigError for " << file;
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    for (const std::string& part : parts) EXPECT_NE(what.find(part), std::string::npos) << what;
  }
}

TEST(ConfigShipped, DefaultDemoLoads) {
  const AppConfig c = load_config(kRepo / "config/default.yaml", {});
  EXPECT_EQ(c.source_uri, "sim:" + (kRepo / "config/scenes/side_cans.yaml").lexically_normal().string());
  EXPECT_DOUBLE_EQ(c.radar.sample_rate_hz, 25.0e6);
  EXPECT_DOUBLE_EQ(c.radar.bandwidth_hz, 7.0e9);
  EXPECT_DOUBLE_EQ(c.radar.carrier_hz, 60.0e9);
  EXPECT_DOUBLE_EQ(c.radar.rx_spacing_m, 1.16e-3);
  EXPECT_DOUBLE_EQ(c.radar.t_sweep_s, 0.005);
  EXPECT_DOUBLE_EQ(c.radar.max_range_m, 4.0);
  EXPECT_DOUBLE_EQ(c.mount.x, 0.0);
  EXPECT_DOUBLE_EQ(c.mount.y, 0.10);
  EXPECT_DOUBLE_EQ(c.mount.z, 0.20);
  EXPECT_DOUBLE_EQ(c.mount.yaw_deg, 90.0);
  EXPECT_FALSE(c.mount.inverted);
  EXPECT_EQ(c.geometry.mode, GeometryMode::Side2d);
  EXPECT_DOUBLE_EQ(c.geometry.fov_azimuth_deg, 80.0);
  EXPECT_DOUBLE_EQ(c.map.resolution_m, 0.025);
  EXPECT_DOUBLE_EQ(c.map.slice_z_min_m, 0.0);
  EXPECT_DOUBLE_EQ(c.map.slice_z_max_m, 0.5);
  EXPECT_EQ(c.out_prefix, "maps/demo");
}

TEST(ConfigShipped, KobukiLoadsWithThesisDefaultsAndNoSource) {
  const AppConfig c = load_config(kRepo / "config/ric60a_kobuki.yaml", {});
  EXPECT_EQ(c.source_uri, "");
  EXPECT_DOUBLE_EQ(c.radar.t_sweep_s, 0.005);
  EXPECT_DOUBLE_EQ(c.mount.yaw_deg, 90.0);
  EXPECT_NEAR(c.mount.z, 0.2, 0.05);
  EXPECT_DOUBLE_EQ(c.doppler.accumulation_distance_m, 0.02);
  EXPECT_EQ(c.doppler.mean, MeanKind::Harmonic);
  EXPECT_DOUBLE_EQ(c.doppler.d_mute_m, 0.30);
  EXPECT_DOUBLE_EQ(c.doppler.loc_search_area, 2.0);
  EXPECT_DOUBLE_EQ(c.doppler.value_search_area_per_m, 500.0);
  EXPECT_DOUBLE_EQ(c.map.resolution_m, 0.025);
}

TEST(ConfigShipped, HelpListsContractKeysWithDefaults) {
  const std::string help = config_keys_help();
  for (const char* key : {"radar.sample_rate_hz", "radar.mount.yaw_deg", "radar.inverted", "geometry.mode",
                          "map.resolution_m", "source.uri", "output.progress_interval_s"})
    EXPECT_NE(help.find(std::string("  ") + key + " "), std::string::npos) << key;
  EXPECT_NE(help.find("side2d|forward2d|ring3d|two_sensor3d, default side2d"), std::string::npos) << help;
  EXPECT_NE(help.find("number (0.001, 1], default 0.025"), std::string::npos) << help;
  EXPECT_NE(help.find("map.clamp_min < map.clamp_max"), std::string::npos) << help;
}

TEST(ConfigKeys, EveryContractKeyIsAcceptedInTheFile) {
  TempDir dir;
  const fs::path file = dir.write("contract.yaml", R"(
radar:
  sample_rate_hz: 20.0e6
  bandwidth_hz: 6.0e9
  carrier_hz: 61.0e9
  rx_spacing_m: 1.2e-3
  mount: {x: 0.1, y: -0.2, z: 0.3, roll_deg: 1, pitch_deg: -2, yaw_deg: -90}
  inverted: true
geometry:
  mode: forward2d
map:
  resolution_m: 0.03
)");
  const AppConfig c = load_config(file, {});
  EXPECT_DOUBLE_EQ(c.radar.sample_rate_hz, 20.0e6);
  EXPECT_DOUBLE_EQ(c.radar.bandwidth_hz, 6.0e9);
  EXPECT_DOUBLE_EQ(c.radar.carrier_hz, 61.0e9);
  EXPECT_DOUBLE_EQ(c.radar.rx_spacing_m, 1.2e-3);
  EXPECT_DOUBLE_EQ(c.mount.x, 0.1);
  EXPECT_DOUBLE_EQ(c.mount.y, -0.2);
  EXPECT_DOUBLE_EQ(c.mount.z, 0.3);
  EXPECT_DOUBLE_EQ(c.mount.roll_deg, 1.0);
  EXPECT_DOUBLE_EQ(c.mount.pitch_deg, -2.0);
  EXPECT_DOUBLE_EQ(c.mount.yaw_deg, -90.0);
  EXPECT_TRUE(c.mount.inverted);
  EXPECT_EQ(c.geometry.mode, GeometryMode::Forward2d);
  EXPECT_DOUBLE_EQ(c.map.resolution_m, 0.03);
  EXPECT_DOUBLE_EQ(c.radar.t_sweep_s, RadarParams{}.t_sweep_s);  // absent: struct default
}

TEST(ConfigKeys, EveryContractKeyIsAcceptedAsOverride) {
  TempDir dir;
  const fs::path file = dir.write("empty.yaml", "");
  const std::vector<std::string> contract = {
      "radar.sample_rate_hz=2.5e7", "radar.bandwidth_hz=7e9",  "radar.carrier_hz=6e10", "radar.rx_spacing_m=0.00116",
      "radar.mount.x=0.5",          "radar.mount.y=0.25",      "radar.mount.z=0.125",   "radar.mount.roll_deg=180",
      "radar.mount.pitch_deg=10",   "radar.mount.yaw_deg=-90", "radar.inverted=true",   "map.resolution_m=0.02"};
  const AppConfig c = load_config(file, contract);
  // Each of the 12, not a sample: a key accepted but stored nowhere would pass a sample.
  EXPECT_DOUBLE_EQ(c.radar.sample_rate_hz, 2.5e7);
  EXPECT_DOUBLE_EQ(c.radar.bandwidth_hz, 7e9);
  EXPECT_DOUBLE_EQ(c.radar.carrier_hz, 6e10);
  EXPECT_DOUBLE_EQ(c.radar.rx_spacing_m, 0.00116);
  EXPECT_DOUBLE_EQ(c.mount.x, 0.5);
  EXPECT_DOUBLE_EQ(c.mount.y, 0.25);
  EXPECT_DOUBLE_EQ(c.mount.z, 0.125);
  EXPECT_DOUBLE_EQ(c.mount.roll_deg, 180.0);
  EXPECT_DOUBLE_EQ(c.mount.pitch_deg, 10.0);
  EXPECT_DOUBLE_EQ(c.mount.yaw_deg, -90.0);
  EXPECT_TRUE(c.mount.inverted);
  EXPECT_DOUBLE_EQ(c.map.resolution_m, 0.02);
  const std::pair<const char*, GeometryMode> modes[] = {{"side2d", GeometryMode::Side2d},
                                                        {"forward2d", GeometryMode::Forward2d},
                                                        {"ring3d", GeometryMode::Ring3d},
                                                        {"two_sensor3d", GeometryMode::TwoSensor3d}};
  for (const auto& [name, mode] : modes)
    EXPECT_EQ(load_config(file, {std::string("geometry.mode=") + name}).geometry.mode, mode) << name;
}

TEST(ConfigOverrides, OverrideBeatsFileAndLaterOverrideWins) {
  TempDir dir;
  const fs::path file = dir.write("base.yaml", "radar:\n  mount:\n    yaw_deg: 90\nmap:\n  resolution_m: 0.05\n");
  const AppConfig c = load_config(file, {"radar.mount.yaw_deg=-90", "map.resolution_m=0.1", "map.resolution_m=0.02",
                                         "doppler.mean=median", "sim.seed=42", "output.prefix=maps/run 1"});
  EXPECT_DOUBLE_EQ(c.mount.yaw_deg, -90.0);
  EXPECT_DOUBLE_EQ(c.map.resolution_m, 0.02);
  EXPECT_EQ(c.doppler.mean, MeanKind::Median);
  EXPECT_EQ(c.sim.seed, 42u);
  EXPECT_EQ(c.out_prefix, "maps/run 1");
}

TEST(ConfigErrors, UnknownKeysAreRejectedWithSuggestion) {
  TempDir dir;
  const fs::path top = dir.write("top.yaml", "radar:\n  carrier_hz: 60e9\nradr:\n  x: 1\n");
  expect_error(top, {}, {"radr: unknown key", "did you mean radar?"});
  const fs::path nested = dir.write("nested.yaml", "radar:\n  mount:\n    yawdeg: 90\n");
  expect_error(nested, {}, {"radar.mount.yawdeg: unknown key", "did you mean radar.mount.yaw_deg?"});
  const fs::path far = dir.write("far.yaml", "colour: blue\n");
  expect_error(far, {}, {"colour: unknown key"});
  const fs::path ok = dir.write("ok.yaml", "");
  expect_error(ok, {"radar.mount.yawdeg=90"}, {"--set radar.mount.yawdeg: unknown key", "radar.mount.yaw_deg"});
  expect_error(ok, {"radar.mount=0"}, {"--set radar.mount: is a section"});
}

TEST(ConfigErrors, WrongTypesAreRejected) {
  TempDir dir;
  const fs::path number = dir.write("number.yaml", "radar:\n  mount:\n    yaw_deg: abc\n");
  expect_error(number, {}, {"radar.mount.yaw_deg: expected a number, got 'abc'"});
  const fs::path quoted = dir.write("quoted.yaml", "map:\n  resolution_m: '0.02'\n");
  expect_error(quoted, {}, {"map.resolution_m: expected a number", "quoted"});
  const fs::path flag = dir.write("flag.yaml", "radar:\n  inverted: 1\n");
  expect_error(flag, {}, {"radar.inverted: expected true or false, got '1'"});
  const fs::path section = dir.write("section.yaml", "radar: 5\n");
  expect_error(section, {}, {"radar: expected a section"});
  const fs::path seed = dir.write("seed.yaml", "sim:\n  seed: -3\n");
  expect_error(seed, {}, {"sim.seed: expected a non-negative integer, got '-3'"});
  expect_error(seed, {"sim.seed=7", "radar.mount.x=[1, 2]"}, {"--set radar.mount.x: expected a number, got a list"});
}

TEST(ConfigErrors, OutOfRangeAndBadEnumAreRejected) {
  TempDir dir;
  const fs::path res = dir.write("res.yaml", "map:\n  resolution_m: -0.1\n");
  expect_error(res, {}, {"map.resolution_m: must be in (0.001, 1] (got -0.1)"});
  const fs::path rate = dir.write("rate.yaml", "radar:\n  sample_rate_hz: 0\n");
  expect_error(rate, {}, {"radar.sample_rate_hz: must be > 0 (got 0)"});
  const fs::path mode = dir.write("mode.yaml", "geometry:\n  mode: sideways\n");
  expect_error(mode, {}, {"geometry.mode: expected one of side2d|forward2d|ring3d|two_sensor3d, got 'sideways'"});
  expect_error(dir.write("ok.yaml", ""), {"doppler.mean=mode"}, {"--set doppler.mean: expected one of harmonic|"});
  expect_error(dir.write("ok.yaml", ""), {"geometry.free_space_every_lines=0"},
               {"--set geometry.free_space_every_lines:", "(got 0)"});
}

TEST(ConfigErrors, CrossKeyRulesAreChecked) {
  TempDir dir;
  const fs::path clamp = dir.write("clamp.yaml", "map:\n  clamp_min: 0.9\n  clamp_max: 0.8\n");
  expect_error(clamp, {}, {"map.clamp_min", "must be < map.clamp_max"});
  const fs::path equal = dir.write("equal.yaml", "map:\n  clamp_min: 0.6\n  clamp_max: 0.6\n");
  expect_error(equal, {}, {"map.clamp_min", "map.clamp_max"});
  const fs::path ok = dir.write("ok.yaml", "");
  expect_error(ok, {"map.slice_z_max_m=-1"}, {"--set map.slice_z_max_m: map.slice_z_min_m (0) must be <"});
  expect_error(ok, {"source.uri=sim:x.yaml", "sim.sweep_period_s=0.001"},
               {"--set sim.sweep_period_s: radar.t_sweep_s (0.005) must be <= sim.sweep_period_s"});
  EXPECT_NO_THROW(load_config(ok, {"source.uri=bag:x.bag", "sim.sweep_period_s=0.001"}));
  expect_error(ok, {"radar.rx_spacing_m=0.003"}, {"--set radar.rx_spacing_m:", "half the wavelength"});
}

TEST(ConfigErrors, BadOverridesAreRejected) {
  TempDir dir;
  const fs::path ok = dir.write("ok.yaml", "");
  expect_error(ok, {"radar.mount.yaw_deg"}, {"--set radar.mount.yaw_deg: an override must be KEY=VALUE"});
  expect_error(ok, {"=5"}, {"--set =5: an override must be KEY=VALUE"});
  expect_error(ok, {"radar.mount.yaw_deg=[1"}, {"--set radar.mount.yaw_deg: value is not valid YAML"});
  expect_error(ok, {"output.prefix="}, {"--set output.prefix: must not be empty"});
}

TEST(ConfigErrors, MissingFileSyntaxErrorAndDuplicatesAreRejected) {
  TempDir dir;
  expect_error(dir.path() / "missing.yaml", {}, {"cannot read", "No such file"});
  expect_error(dir.path(), {}, {"is a directory"});
  const fs::path syntax = dir.write("syntax.yaml", "radar:\n  carrier_hz: 60e9\n  mount: [1, 2\n");
  expect_error(syntax, {}, {"line ", "YAML syntax error"});
  const fs::path list = dir.write("list.yaml", "- 1\n- 2\n");
  expect_error(list, {}, {"expected a map of sections"});
  const fs::path dup = dir.write("dup.yaml", "map:\n  resolution_m: 0.02\nmap:\n  resolution_m: 0.03\n");
  expect_error(dup, {}, {"map.resolution_m: duplicate key"});
}

TEST(ConfigErrors, ErrorCarriesFileAndKey) {
  TempDir dir;
  const fs::path file = dir.write("bad.yaml", "radar:\n  mount:\n    yaw_deg: abc\n");
  try {
    load_config(file, {});
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(e.key(), "radar.mount.yaw_deg");
    EXPECT_FALSE(e.from_override());
  }
}

TEST(ConfigSource, FilePathsAreRelativeToTheConfigDirectory) {
  TempDir dir;
  const fs::path file = dir.write("cfg.yaml", "source:\n  uri: sim:scenes/../scenes/a.yaml\n");
  EXPECT_EQ(load_config(file, {}).source_uri, "sim:" + (dir.path() / "scenes/a.yaml").string());

  const fs::path rel = fs::relative(file, fs::current_path());
  ASSERT_TRUE(rel.is_relative());
  EXPECT_EQ(load_config(rel, {}).source_uri,
            "sim:" + (rel.parent_path() / "scenes/a.yaml").lexically_normal().string());

  const fs::path bag = dir.write("bag.yaml", "source:\n  uri: bag:rec/scan.bag\n");
  EXPECT_EQ(load_config(bag, {}).source_uri, "bag:" + (dir.path() / "rec/scan.bag").string());
  const fs::path abs = dir.write("abs.yaml", "source:\n  uri: sim:/data/s.yaml\n");
  EXPECT_EQ(load_config(abs, {}).source_uri, "sim:/data/s.yaml");
  const fs::path tcp = dir.write("tcp.yaml", "source:\n  uri: tcp:10.0.0.2:5000\n");
  EXPECT_EQ(load_config(tcp, {}).source_uri, "tcp:10.0.0.2:5000");
}

TEST(ConfigSource, OverridePathsAreRelativeToTheCurrentDirectory) {
  TempDir dir;
  const fs::path file = dir.write("cfg.yaml", "source:\n  uri: sim:scenes/a.yaml\n");
  EXPECT_EQ(load_config(file, {"source.uri=sim:scenes/b.yaml"}).source_uri, "sim:scenes/b.yaml");
  EXPECT_EQ(load_config(file, {"source.uri=usb"}).source_uri, "usb");
}

}  // namespace
}  // namespace omni
