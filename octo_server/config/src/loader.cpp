// The application's configuration: the key tables every module declares beside its options,
// composed under their sections, plus the application's own keys and the rules across modules,
// read by the YAML key engine (radar_io/config).
#include "octo_server/config/loader.hpp"

#include <algorithm>
#include <string_view>
#include <utility>

#include "cone_projection/option_keys.hpp"
#include "doppler/option_keys.hpp"
#include "octo_server/live/http_option_keys.hpp"
#include "octo_server/live/option_keys.hpp"
#include "octo_server/map/option_keys.hpp"
#include "octo_server/ros/option_keys.hpp"
#include "octo_server/run/offline_option_keys.hpp"
#include "radar_io/bag/option_keys.hpp"
#include "radar_io/config/yaml_keys.hpp"
#include "radar_io/core/option_key_builders.hpp"
#include "radar_io/core/option_rules.hpp"
#include "radar_io/core/radar_option_keys.hpp"
#include "radar_io/signal/option_keys.hpp"
#include "radar_io/usb/option_keys.hpp"
#include "sim/option_keys.hpp"

namespace omni {

namespace {

namespace fs = std::filesystem;

// The member of AppConfig a key or rule reads (works on const and non-const configs).
#define OMNI_APP(member) \
  [](auto& c) -> auto& { \
    return c.member;     \
  }

// `sim:` / `bag:` + relative path: resolved against base (the config file's directory).
std::string resolve_source(const std::string& uri, const fs::path& base) {
  for (const std::string_view scheme : {"sim:", "bag:"}) {
    if (!uri.starts_with(scheme)) continue;
    const fs::path p(uri.substr(scheme.size()));
    if (base.empty() || p.empty() || p.is_absolute()) return uri;
    return std::string(scheme) + (base / p).lexically_normal().string();
  }
  return uri;
}

// The application's own keys: where the frames come from and where the maps go.
void add_app_keys(OptionKeys<AppConfig>& t) {
  t.push_back(keys::custom<AppConfig>(
      "source.uri", "string",
      [](AppConfig& c, const std::string& text, const fs::path& base) { c.source_uri = resolve_source(text, base); },
      [](const AppConfig& c) { return "\"" + c.source_uri + "\""; },
      "sim:SCENE.yaml | bag:FILE.bag | usb[:SERIAL] | tcp:HOST:PORT | ros; relative paths from the file are taken from "
      "its "
      "directory"));
  t.push_back(keys::text<AppConfig>("output.prefix", OMNI_APP(out_prefix),
                                    "output path prefix, relative to the current directory"));
  t.push_back(keys::number<AppConfig>("output.progress_interval_s", OMNI_APP(progress_interval_s), key_range::above(0),
                                      "period of the progress line (s)"));
  t.push_back(keys::text<AppConfig>("source.poses", OMNI_APP(poses_uri),
                                    "pose input of a pose-less radar (usb): tcp:HOST:PORT (connect) | udp:HOST:PORT "
                                    "(bind); lines 'stamp frame x y z qx qy qz qw [vx vy vz wx wy wz]'"));
}

// Every key, in help order: each module's table under its section, the application's keys.
const OptionKeys<AppConfig>& app_keys() {
  static const OptionKeys<AppConfig> table = [] {
    OptionKeys<AppConfig> t;
    keys::nest(t, "radar.", radar_params_option_keys(), OMNI_APP(radar));
    keys::nest(t, "radar.", range_fft_option_keys(), OMNI_APP(range_fft));
    keys::nest(t, "radar.mount.", radar_mount_option_keys(), OMNI_APP(mount), "", {{"inverted", "radar.inverted"}});
    keys::nest(t, "radar.mount2.", radar_mount_option_keys(), OMNI_APP(mount2),
               "two_sensor3d: sensor 1: ", {{"inverted", "radar.inverted2"}});
    keys::nest(t, "sim.", sim_option_keys(), OMNI_APP(sim));
    keys::nest(t, "doppler.", doppler_option_keys(), OMNI_APP(doppler));
    keys::nest(t, "geometry.", projection_option_keys(), OMNI_APP(geometry));
    keys::nest(t, "map.", map_option_keys(), OMNI_APP(map));
    add_app_keys(t);
    keys::nest(t, "live.", live_option_keys(), OMNI_APP(live));
    keys::nest(t, "offline.", offline_option_keys(), OMNI_APP(offline));
    keys::nest(t, "http.", http_option_keys(), OMNI_APP(http));
    keys::nest(t, "bag.", bag_option_keys(), OMNI_APP(bag));
    keys::nest(t, "ros.", ros_option_keys(), OMNI_APP(ros));
    keys::nest(t, "radar.usb.", usb_kit_option_keys(), OMNI_APP(usb));
    return t;
  }();
  return table;
}

OptionRule<AppConfig> for_sim_sources(OptionRule<AppConfig> r) {
  r.text = [t = r.text](const std::string& p) { return t(p) + " (sim: sources)"; };
  r.violation = [v = r.violation](const AppConfig& c, const std::string& p) -> std::optional<std::string> {
    return c.source_uri.starts_with("sim:") ? v(c, p) : std::nullopt;
  };
  return r;
}

// Every rule: the modules' own and those across modules.
const OptionRules<AppConfig>& app_rules() {
  static const OptionRules<AppConfig> table = [] {
    OptionRules<AppConfig> t;
    t.push_back(for_sim_sources(keys::ordered<AppConfig>("radar.t_sweep_s", OMNI_APP(radar.t_sweep_s),
                                                         "<=", "sim.sweep_period_s", OMNI_APP(sim.sweep_period_s))));
    keys::nest(t, "radar.", radar_params_option_rules(), OMNI_APP(radar));
    t.push_back(keys::ordered<AppConfig>("doppler.d_mute_m", OMNI_APP(doppler.d_mute_m), "<", "radar.max_range_m",
                                         OMNI_APP(radar.max_range_m)));
    keys::nest(t, "map.", map_option_rules(), OMNI_APP(map));
    keys::nest(t, "radar.usb.", usb_kit_option_rules(), OMNI_APP(usb));
    return t;
  }();
  return table;
}

#undef OMNI_APP

const KeySet& app_key_set() {
  static const KeySet set = KeySet::of(app_keys());
  return set;
}

// The defaults with the `given` values (from `name`) and then `overrides` set, rules checked.
AppConfig configure(Given given, const std::vector<std::string>& overrides, const std::string& name) {
  try {
    for (const std::string& ov : overrides) add_override(ov, app_key_set(), name, given);
    AppConfig cfg;
    const KeySource source{name, "", Syntax::Plain};
    assign(app_keys(), given, source, cfg);
    check_rules(cfg, app_rules(), given, source);
    return cfg;
  } catch (const KeyError& e) {
    throw ConfigError(e.file(), e.key(), e.message(), e.from_override());
  }
}

}  // namespace

AppConfig load_config(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  const std::string name = file.string();
  Given given;
  try {
    flatten(read_yaml_file(file, name), app_key_set(), KeySource{name, "", Syntax::Plain}, file.parent_path(), given);
  } catch (const KeyError& e) {
    throw ConfigError(e.file(), e.key(), e.message(), e.from_override());
  }
  return configure(std::move(given), overrides, name);
}

AppConfig load_default_config(const std::vector<std::string>& overrides) {
  return configure({}, overrides, "(built-in defaults)");
}

std::string config_keys_help() {
  const AppConfig defaults;
  std::size_t width = 0;
  for (const OptionKey<AppConfig>& k : app_keys()) width = std::max(width, k.info.path.size());
  std::string out;
  for (const OptionKey<AppConfig>& k : app_keys())
    out += "  " + k.info.path + std::string(width + 2 - k.info.path.size(), ' ') + k.info.type + ", default " +
           k.show(defaults) + ": " + k.info.help + "\n";
  out += "Rules between keys:\n";
  for (const OptionRule<AppConfig>& r : app_rules()) out += "  " + r.text("") + "\n";
  return out;
}

}  // namespace omni
