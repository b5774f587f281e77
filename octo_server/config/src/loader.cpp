#include "octo_server/config/loader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <utility>

#include "radar_io/usb/ric_config.hpp"

namespace omni {

namespace {

namespace fs = std::filesystem;
using namespace std::string_literals;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string compose(const std::string& file, const std::string& key, const std::string& message,
                    bool from_override) {
  std::string s = file + ": ";
  if (!key.empty()) s += (from_override ? "--set " : "") + key + ": ";
  return s + message;
}

// One given value: the YAML node, whether it came from --set, and the directory relative paths
// in it are taken against ("" = the current directory).
struct Entry {
  YAML::Node node;
  bool from_override = false;
  fs::path base_dir;
};
using Flat = std::map<std::string, Entry>;  // dotted key path -> value

// The key being parsed, for error messages.
struct Ctx {
  const std::string& file;
  const std::string& key;
  const Entry& entry;
  [[noreturn]] void fail(const std::string& message) const {
    throw ConfigError(file, key, message, entry.from_override);
  }
};

// Shortest text that reads back as v; plain decimals (0.0005, 25000000) unless very long.
std::string fmt(double v) {
  char buf[64];
  const auto fixed = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  if (fixed.ec == std::errc() && fixed.ptr - buf <= 12) return {buf, fixed.ptr};
  return {buf, std::to_chars(buf, buf + sizeof buf, v).ptr};
}

std::string shown(const YAML::Node& n) {
  if (n.IsNull()) return "an empty value";
  if (n.IsMap()) return "a map";
  if (n.IsSequence()) return "a list";
  return "'" + n.Scalar() + "'";
}

// The text of an unquoted scalar (numbers and booleans must not be quoted).
const std::string& plain_scalar(const Ctx& x, const std::string& expected) {
  const YAML::Node& n = x.entry.node;
  if (!n.IsScalar() || n.Tag() != "?")
    x.fail("expected " + expected + ", got " + shown(n) + (n.IsScalar() ? " (quoted: a string)" : ""));
  return n.Scalar();
}

double parse_number(const Ctx& x) {
  const std::string& s = plain_scalar(x, "a number");
  std::string_view t = s;
  if (t.starts_with('+') && !t.starts_with("+-")) t.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v))
    x.fail("expected a number, got '" + s + "'");
  return v;
}

std::string parse_text(const Ctx& x) {
  const YAML::Node& n = x.entry.node;
  if (n.IsNull()) return "";
  if (!n.IsScalar()) x.fail("expected a string, got " + shown(n));
  return n.Scalar();
}

// Allowed values of a number: an interval with open or closed ends (infinite = unbounded).
struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;

  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  bool unbounded() const { return lo == -kInf && hi == kInf; }
  std::string str() const {  // "(0.001, 1]", "> 0", ">= 0"
    if (hi == kInf) return (lo_open ? "> " : ">= ") + fmt(lo);
    return (lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + (hi_open ? ")" : "]");
  }
};
Range any() { return {}; }
Range above(double lo) { return {lo, kInf, true, false}; }
Range at_least(double lo) { return {lo, kInf, false, false}; }
Range open(double lo, double hi) { return {lo, hi, true, true}; }
Range left_open(double lo, double hi) { return {lo, hi, true, false}; }
Range closed(double lo, double hi) { return {lo, hi, false, false}; }

// One configuration key: its dotted path, how to parse a value into an AppConfig, and how to
// show the current value (for --help defaults).
struct KeySpec {
  std::string path, type, help;
  std::function<void(AppConfig&, const Ctx&)> set;
  std::function<std::string(const AppConfig&)> show;
};

template <class Get>
KeySpec number(std::string path, Get get, Range r, std::string help) {
  return {std::move(path), r.unbounded() ? "number" : "number " + r.str(), std::move(help),
          [get, r](AppConfig& c, const Ctx& x) {
            const double v = parse_number(x);
            if (!r.contains(v))
              x.fail("must be " + (r.hi == kInf ? "" : "in "s) + r.str() + " (got " +
                     x.entry.node.Scalar() + ")");
            get(c) = v;
          },
          [get](const AppConfig& c) { return fmt(get(c)); }};
}

template <class Get>
KeySpec count(std::string path, Get get, std::string help) {
  return {std::move(path), "integer >= 0", std::move(help),
          [get](AppConfig& c, const Ctx& x) {
            const std::string& s = plain_scalar(x, "a non-negative integer");
            std::uint64_t v = 0;
            const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
            if (ec != std::errc() || end != s.data() + s.size())
              x.fail("expected a non-negative integer, got '" + s + "'");
            get(c) = v;
          },
          [get](const AppConfig& c) { return std::to_string(get(c)); }};
}

template <class Get>
KeySpec integer(std::string path, Get get, int lo, int hi, std::string help) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return {std::move(path), "integer " + range, std::move(help),
          [get, lo, hi, range](AppConfig& c, const Ctx& x) {
            const std::string& s = plain_scalar(x, "an integer");
            int v = 0;
            const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
            if (ec != std::errc() || end != s.data() + s.size()) x.fail("expected an integer, got '" + s + "'");
            if (v < lo || v > hi) x.fail("must be in " + range + " (got " + s + ")");
            get(c) = v;
          },
          [get](const AppConfig& c) { return std::to_string(get(c)); }};
}

// A list of numbers in `r`, e.g. [-60, -30, 0, 30, 60].
template <class Get>
KeySpec number_list(std::string path, Get get, Range r, std::string help) {
  return {std::move(path), "list of numbers " + r.str(), std::move(help),
          [get, r](AppConfig& c, const Ctx& x) {
            const YAML::Node& n = x.entry.node;
            if (!n.IsSequence()) x.fail("expected a list of numbers, got " + shown(n));
            std::vector<double> values;
            for (std::size_t i = 0; i < n.size(); ++i) {
              const Entry item{n[i], x.entry.from_override, x.entry.base_dir};
              const std::string key = x.key + "[" + std::to_string(i) + "]";
              const double v = parse_number(Ctx{x.file, key, item});
              if (!r.contains(v)) Ctx{x.file, key, item}.fail("must be " + r.str() + " (got " + n[i].Scalar() + ")");
              values.push_back(v);
            }
            get(c) = std::move(values);
          },
          [get](const AppConfig& c) {
            std::string out = "[";
            for (double v : get(c)) out += (out.size() > 1 ? ", " : "") + fmt(v);
            return out + "]";
          }};
}

template <class Get>
KeySpec flag(std::string path, Get get, std::string help) {
  return {std::move(path), "bool", std::move(help),
          [get](AppConfig& c, const Ctx& x) {
            const std::string& s = plain_scalar(x, "true or false");
            if (s != "true" && s != "false") x.fail("expected true or false, got '" + s + "'");
            get(c) = s == "true";
          },
          [get](const AppConfig& c) -> std::string { return get(c) ? "true" : "false"; }};
}

template <class E, class Get>
KeySpec choice(std::string path, Get get, std::vector<std::pair<std::string, E>> names,
               std::string help) {
  std::string list;
  for (const auto& [name, value] : names) list += (list.empty() ? "" : "|") + name;
  return {std::move(path), list, std::move(help),
          [get, names, list](AppConfig& c, const Ctx& x) {
            const std::string& s = plain_scalar(x, "one of " + list);
            const auto it = std::find_if(names.begin(), names.end(),
                                         [&](const auto& n) { return n.first == s; });
            if (it == names.end()) x.fail("expected one of " + list + ", got '" + s + "'");
            get(c) = it->second;
          },
          [get, names](const AppConfig& c) {
            for (const auto& [name, value] : names)
              if (value == get(c)) return name;
            return std::string("?");
          }};
}

template <class Get>
KeySpec text(std::string path, Get get, std::string help) {
  return {std::move(path), "string", std::move(help),
          [get](AppConfig& c, const Ctx& x) {
            std::string s = parse_text(x);
            if (s.empty()) x.fail("must not be empty");
            get(c) = std::move(s);
          },
          [get](const AppConfig& c) { return "\"" + get(c) + "\""; }};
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

template <class Get>
KeySpec source(std::string path, Get get, std::string help) {
  return {std::move(path), "string", std::move(help),
          [get](AppConfig& c, const Ctx& x) { get(c) = resolve_source(parse_text(x), x.entry.base_dir); },
          [get](const AppConfig& c) { return "\"" + get(c) + "\""; }};
}

// A file path, "" = none; a relative path from the file is taken from the file's directory.
template <class Get>
KeySpec file_path(std::string path, Get get, std::string help) {
  return {std::move(path), "path", std::move(help),
          [get](AppConfig& c, const Ctx& x) {
            const fs::path p(parse_text(x));
            const bool keep = p.empty() || p.is_absolute() || x.entry.base_dir.empty();
            get(c) = keep ? p.string() : (x.entry.base_dir / p).lexically_normal().string();
          },
          [get](const AppConfig& c) { return "\"" + get(c) + "\""; }};
}

// The field of AppConfig a key fills (works on const and non-const configs).
#define OMNI_FIELD(member) [](auto& c) -> auto& { return c.member; }

const std::vector<KeySpec>& keys() {
  static const std::vector<KeySpec> table = {
      number("radar.sample_rate_hz", OMNI_FIELD(radar.sample_rate_hz), above(0), "ADC sample rate per channel (Hz)"),
      number("radar.bandwidth_hz", OMNI_FIELD(radar.bandwidth_hz), above(0), "sweep bandwidth of one half sweep (Hz)"),
      number("radar.carrier_hz", OMNI_FIELD(radar.carrier_hz), above(0), "carrier frequency (Hz); wavelength = c / carrier"),
      number("radar.rx_spacing_m", OMNI_FIELD(radar.rx_spacing_m), above(0), "Rx2 offset along the sensor's +y (m)"),
      number("radar.t_sweep_s", OMNI_FIELD(radar.t_sweep_s), closed(0.0005, 0.05), "whole triangular sweep, rising + falling half (s)"),
      number("radar.max_range_m", OMNI_FIELD(radar.max_range_m), left_open(0, 50), "range bins kept up to here (m)"),
      choice<RangeFftMode>("radar.range_fft", OMNI_FIELD(range_fft.mode), {{"fast", RangeFftMode::Fast}, {"full", RangeFftMode::Full}}, "packed echoes -> range profiles: fast (decimate the bits, short FFT) or full (reference: full-length FFT)"),
      number("radar.mount.x", OMNI_FIELD(mount.x), any(), "radar position in the base frame, forward (m)"),
      number("radar.mount.y", OMNI_FIELD(mount.y), any(), "radar position in the base frame, left (m)"),
      number("radar.mount.z", OMNI_FIELD(mount.z), any(), "radar position in the base frame, up (m)"),
      number("radar.mount.roll_deg", OMNI_FIELD(mount.roll_deg), closed(-360, 360), "roll about the boresight, applied last (deg)"),
      number("radar.mount.pitch_deg", OMNI_FIELD(mount.pitch_deg), closed(-360, 360), "pitch, applied after yaw (deg)"),
      number("radar.mount.yaw_deg", OMNI_FIELD(mount.yaw_deg), closed(-360, 360), "boresight heading, counter-clockwise from base +x (deg)"),
      flag("radar.inverted", OMNI_FIELD(mount.inverted), "mounted upside down (180 deg about the boresight): negates the DOA"),
      number("radar.mount2.x", OMNI_FIELD(mount2.x), any(), "two_sensor3d: sensor 1's position in the base frame, forward (m)"),
      number("radar.mount2.y", OMNI_FIELD(mount2.y), any(), "two_sensor3d: sensor 1's position in the base frame, left (m)"),
      number("radar.mount2.z", OMNI_FIELD(mount2.z), any(), "two_sensor3d: sensor 1's position in the base frame, up (m)"),
      number("radar.mount2.roll_deg", OMNI_FIELD(mount2.roll_deg), closed(-360, 360), "two_sensor3d: sensor 1's roll about its boresight, applied last (deg)"),
      number("radar.mount2.pitch_deg", OMNI_FIELD(mount2.pitch_deg), closed(-360, 360), "two_sensor3d: sensor 1's pitch, applied after yaw (deg)"),
      number("radar.mount2.yaw_deg", OMNI_FIELD(mount2.yaw_deg), closed(-360, 360), "two_sensor3d: sensor 1's boresight heading from base +x (deg)"),
      flag("radar.inverted2", OMNI_FIELD(mount2.inverted), "two_sensor3d: sensor 1 mounted upside down: negates its DOA"),
      count("sim.seed", OMNI_FIELD(sim.seed), "random seed of the simulator"),
      choice<SimLevel>("sim.level", OMNI_FIELD(sim.level), {{"profile", SimLevel::Profile}, {"raw", SimLevel::Raw}}, "profile: complex range profiles; raw: packed echoes"),
      number("sim.sweep_period_s", OMNI_FIELD(sim.sweep_period_s), left_open(0, 1), "start of one sweep to the next (s)"),
      number("sim.noise_v", OMNI_FIELD(sim.noise_v), at_least(0), "std-dev of complex noise per range bin and channel (V)"),
      number("sim.echo_scale_v", OMNI_FIELD(sim.echo_scale_v), above(0), "echo of a 1 m^2 reflector at 1 m on boresight (V)"),
      number("sim.crosstalk_v", OMNI_FIELD(sim.crosstalk_v), at_least(0), "transmit crosstalk peak at 0 m (V)"),
      number("sim.raw_crosstalk_v", OMNI_FIELD(sim.raw_crosstalk_v), closed(-1.2, 3.6), "raw level: crosstalk as a DC on each of I and Q (V); the one-bit ADC spans [-1.2, 3.6] V"),
      number("sim.body_echo_v", OMNI_FIELD(sim.body_echo_v), at_least(0), "steady robot-body / floor echo (V)"),
      number("sim.body_echo_range_m", OMNI_FIELD(sim.body_echo_range_m), at_least(0), "range of the body echo (m)"),
      number("sim.beam_azimuth_3db_deg", OMNI_FIELD(sim.beam_azimuth_3db_deg), left_open(0, 90), "half-power half-angle of the beam in azimuth (deg)"),
      number("sim.beam_elevation_3db_deg", OMNI_FIELD(sim.beam_elevation_3db_deg), left_open(0, 90), "half-power half-angle of the beam in elevation (deg)"),
      integer("sim.receivers", OMNI_FIELD(sim.receivers), 2, 3, "receivers per radar: 2 (Rx1, Rx2) or 3 (Rx3 along the sensor's +z: elevation DOA)"),
      number("doppler.accumulation_distance_m", OMNI_FIELD(doppler.accumulation_distance_m), left_open(0, 1), "radar travel binned into one range line (m)"),
      choice<MeanKind>("doppler.mean", OMNI_FIELD(doppler.mean), {{"harmonic", MeanKind::Harmonic}, {"geometric", MeanKind::Geometric}, {"arithmetic", MeanKind::Arithmetic}, {"trimmed50", MeanKind::Trimmed50}, {"median", MeanKind::Median}}, "how the sweeps of a bin are averaged"),
      number("doppler.d_mute_m", OMNI_FIELD(doppler.d_mute_m), at_least(0), "ranges below this are muted (crosstalk, body echo) (m)"),
      number("doppler.min_peak_height", OMNI_FIELD(doppler.min_peak_height), at_least(0), "absolute floor on peak height (V), 0 = off"),
      number("doppler.min_peak_snr_db", OMNI_FIELD(doppler.min_peak_snr_db), at_least(0), "peak height above the line's median (dB)"),
      number("doppler.value_search_area_per_m", OMNI_FIELD(doppler.value_search_area_per_m), above(0), "ValueSearchArea: |ln(I_k / I_k-1)| per metre travelled (1/m)"),
      number("doppler.loc_search_area", OMNI_FIELD(doppler.loc_search_area), above(0), "LocSearchArea: |range change| per metre travelled (v_R)"),
      number("doppler.min_line_travel_m", OMNI_FIELD(doppler.min_line_travel_m), above(0), "lines closer than this in mileage are not compared (m)"),
      choice<ThresholdKind>("doppler.threshold", OMNI_FIELD(doppler.threshold), {{"median_snr", ThresholdKind::MedianSnr}, {"cfar", ThresholdKind::Cfar}}, "peak threshold: over the line's median, or CFAR"),
      choice<CfarKind>("doppler.cfar.kind", OMNI_FIELD(doppler.cfar.kind), {{"ca", CfarKind::CellAveraging}, {"os", CfarKind::OrderedStatistic}}, "CFAR: cell-averaging or ordered-statistic"),
      integer("doppler.cfar.guard_cells", OMNI_FIELD(doppler.cfar.guard_cells), 0, 50, "CFAR guard cells per side"),
      integer("doppler.cfar.training_cells", OMNI_FIELD(doppler.cfar.training_cells), 1, 200, "CFAR training cells per side"),
      number("doppler.cfar.pfa", OMNI_FIELD(doppler.cfar.pfa), open(0, 0.5), "CFAR false-alarm probability per cell"),
      number("doppler.cfar.os_rank", OMNI_FIELD(doppler.cfar.os_rank), left_open(0, 1), "OS-CFAR rank as a fraction of the training cells"),
      number("doppler.interference.jump_db", OMNI_FIELD(doppler.interference.jump_db), above(0), "noise-floor jump over the running median that skips a sweep (dB)"),
      integer("doppler.interference.history_sweeps", OMNI_FIELD(doppler.interference.history_sweeps), 5, 100000, "sweeps in the running median of the noise floor"),
      flag("doppler.skip_first_peak", OMNI_FIELD(doppler.skip_first_peak), "ignore the first peak of every line (SkipFirstPeak)"),
      flag("doppler.range_compensation.enabled", OMNI_FIELD(doppler.range_compensation.enabled), "apply f_r(d) = (c_a + (d c_b / c_c)^-4)^-1 to the lines"),
      number("doppler.range_compensation.c_a", OMNI_FIELD(doppler.range_compensation.c_a), above(0), "f_r constant c_a"),
      number("doppler.range_compensation.c_b", OMNI_FIELD(doppler.range_compensation.c_b), above(0), "f_r constant c_b"),
      number("doppler.range_compensation.c_c", OMNI_FIELD(doppler.range_compensation.c_c), above(0), "f_r constant c_c (m)"),
      number_list("doppler.angle_compensation.azimuth_deg", OMNI_FIELD(doppler.angle_compensation.azimuth_deg), closed(-180, 180), "f_a table: azimuths off the boresight, ascending (deg)"),
      number_list("doppler.angle_compensation.factor", OMNI_FIELD(doppler.angle_compensation.factor), above(0), "f_a table: intensity factor per azimuth"),
      flag("doppler.subbin_correction", OMNI_FIELD(doppler.subbin_correction), "correct the S-shaped bias of the Gaussian sub-bin fit"),
      number("doppler.track_window_m", OMNI_FIELD(doppler.track_window_m), left_open(0, 2), "radar travel over which v_D/v_R is fitted along a track (m)"),
      integer("doppler.max_track_gap_lines", OMNI_FIELD(doppler.max_track_gap_lines), 0, 100, "lines a track may miss before it ends"),
      number("doppler.max_fit_rms_m", OMNI_FIELD(doppler.max_fit_rms_m), closed(0, 1), "largest RMS residual of a track's range fit that is still mapped (m; 0 = off)"),
      number("doppler.doa_min_snr_db", OMNI_FIELD(doppler.doa_min_snr_db), at_least(0), "weakest detection (dB over the floor) given a DOA side"),
      number("doppler.doa_min_coherence", OMNI_FIELD(doppler.doa_min_coherence), closed(0, 1), "least phase coherence along a track for a DOA"),
      integer("doppler.dynamic_min_fits", OMNI_FIELD(doppler.dynamic_min_fits), 1, 1000, "consecutive fits with |v_D/v_R| significantly > 1 that mark a track dynamic"),
      number("doppler.dynamic_sigma", OMNI_FIELD(doppler.dynamic_sigma), closed(0, 100), "|v_D/v_R| - 1 must exceed this many standard errors of the fit to count as motion (less: alpha = 0, kept)"),
      number("doppler.dynamic_ratio_margin", OMNI_FIELD(doppler.dynamic_ratio_margin), closed(0, 1), "|v_D/v_R| - 1 must also exceed this to count as motion (odometry scale error)"),
      choice<GeometryMode>("geometry.mode", OMNI_FIELD(geometry.mode), {kGeometryModes.begin(), kGeometryModes.end()}, "reprojection geometry"),
      number("geometry.fov_azimuth_deg", OMNI_FIELD(geometry.fov_azimuth_deg), left_open(0, 180), "half-angle of the azimuth field of view (deg)"),
      number("geometry.fov_elevation_deg", OMNI_FIELD(geometry.fov_elevation_deg), left_open(0, 90), "half-angle of the elevation field of view (deg)"),
      choice<UnknownSide>("geometry.unknown_side", OMNI_FIELD(geometry.unknown_side), {{"split", UnknownSide::Split}, {"skip", UnknownSide::Skip}}, "forward2d: a detection (side_decision detection) or a track (side_decision track) whose side the DOA cannot tell"),
      number("geometry.side_min_separation_deg", OMNI_FIELD(geometry.side_min_separation_deg), closed(0, 90), "forward2d, side_decision detection: DOA margin between the mirror candidates (deg)"),
      choice<SideDecision>("geometry.side_decision", OMNI_FIELD(geometry.side_decision), {{"track", SideDecision::Track}, {"detection", SideDecision::Detection}}, "forward2d: the side is decided per track from its accumulated DOA (its detections wait), or per detection"),
      number("geometry.side_decision_llr", OMNI_FIELD(geometry.side_decision_llr), closed(0.1, 1000), "forward2d, side_decision track: log-likelihood ratio of left over right that decides a track"),
      number("geometry.undecided_split_max_offset_m", OMNI_FIELD(geometry.undecided_split_max_offset_m), closed(0, 10), "forward2d, side_decision track, unknown_side split: a track that never decided is split only within this of the path line, skipped farther out (m)"),
      number("geometry.side_doa_sigma_deg", OMNI_FIELD(geometry.side_doa_sigma_deg), closed(0, 45), "forward2d, side_decision track: bearing error added to the DOA's phase noise (deg)"),
      number("geometry.max_cross_range_sigma_m", OMNI_FIELD(geometry.max_cross_range_sigma_m), closed(0, 10), "largest cross-range standard error R sigma(v_D/v_R) / sin(alpha) still mapped (m; 0 = off)"),
      number("geometry.spread_max_arc_m", OMNI_FIELD(geometry.spread_max_arc_m), closed(0, 10), "forward2d: a detection over max_cross_range_sigma_m is spread over its possible arc when that is at most this long (m; 0 = rejected)"),
      number("geometry.doa_tolerance_deg", OMNI_FIELD(geometry.doa_tolerance_deg), closed(0, 90), "ring3d / two_sensor3d: measured DOA +- this narrows the arc or gates candidates (deg)"),
      number("geometry.two_sensor_gap_m", OMNI_FIELD(geometry.two_sensor_gap_m), left_open(0, 1), "two_sensor3d: largest gap between the two radars' circles that still meets (m)"),
      flag("geometry.ground_constraint", OMNI_FIELD(geometry.ground_constraint), "two_sensor3d: drop intersections below geometry.ground_z_m"),
      number("geometry.ground_z_m", OMNI_FIELD(geometry.ground_z_m), any(), "two_sensor3d: height of the ground in the world frame (m)"),
      flag("geometry.free_space", OMNI_FIELD(geometry.free_space), "map range bins without a peak as free space on their arc (2D) or shell (3D)"),
      choice<FreeSpaceExtent>("geometry.free_space_extent", OMNI_FIELD(geometry.free_space_extent), {{"first_peak", FreeSpaceExtent::FirstPeak}, {"all_bins", FreeSpaceExtent::AllBins}}, "free space: bins nearer than the first echo (first_peak) or every empty bin (all_bins)"),
      number("geometry.free_space_fov_scale", OMNI_FIELD(geometry.free_space_fov_scale), left_open(0, 1), "free space only inside this fraction of the FOV half-angles"),
      number("geometry.free_space_weight", OMNI_FIELD(geometry.free_space_weight), left_open(0, 1), "weight of one free-space miss update of a voxel per line"),
      number("geometry.free_space_peak_margin_m", OMNI_FIELD(geometry.free_space_peak_margin_m), closed(0, 1), "bins within a peak's FWHM / 2 + this are not free (m)"),
      number("geometry.free_space_arc_step_voxels", OMNI_FIELD(geometry.free_space_arc_step_voxels), closed(0.05, 10), "2D free space: sample spacing along the arc (voxels)"),
      number("geometry.free_space_shell_step_voxels", OMNI_FIELD(geometry.free_space_shell_step_voxels), closed(0.05, 20), "3D free space: sample spacing on the shell (voxels)"),
      number("map.resolution_m", OMNI_FIELD(map.resolution_m), left_open(0.001, 1), "voxel edge length (m)"),
      number("map.prob_hit", OMNI_FIELD(map.prob_hit), open(0.5, 1), "occupancy probability of a hit"),
      number("map.prob_miss", OMNI_FIELD(map.prob_miss), open(0, 0.5), "occupancy probability of a miss"),
      number("map.clamp_min", OMNI_FIELD(map.clamp_min), open(0, 1), "lower clamping probability"),
      number("map.clamp_max", OMNI_FIELD(map.clamp_max), open(0, 1), "upper clamping probability"),
      number("map.occupancy_thresh", OMNI_FIELD(map.occupancy_thresh), open(0, 1), "a voxel above this probability is occupied"),
      number("map.miss_view_cone_deg", OMNI_FIELD(map.miss_view_cone_deg), left_open(0, 180), "a miss lowers a hit voxel only from within this angle of a direction it was hit from (deg; 180 = always)"),
      number("map.slice_z_min_m", OMNI_FIELD(map.slice_z_min_m), any(), "bottom of the 2D slice's z band, world frame (m)"),
      number("map.slice_z_max_m", OMNI_FIELD(map.slice_z_max_m), any(), "top of the 2D slice's z band, world frame (m)"),
      number("map.slice_occupied_thresh", OMNI_FIELD(map.slice_occupied_thresh), open(0, 1), "occupied_thresh written to the slice YAML"),
      number("map.slice_free_thresh", OMNI_FIELD(map.slice_free_thresh), open(0, 1), "free_thresh written to the slice YAML"),
      source("source.uri", OMNI_FIELD(source_uri), "sim:SCENE.yaml | bag:FILE.bag | usb[:SERIAL] | tcp:HOST:PORT; relative paths from the file are taken from its directory"),
      text("output.prefix", OMNI_FIELD(out_prefix), "output path prefix, relative to the current directory"),
      number("output.progress_interval_s", OMNI_FIELD(progress_interval_s), above(0), "period of the progress line (s)"),
      text("source.poses", OMNI_FIELD(poses_uri), "pose input of a pose-less radar (usb): tcp:HOST:PORT (connect) | udp:HOST:PORT (bind); lines 'stamp frame x y z qx qy qz qw [vx vy vz wx wy wz]'"),
      integer("live.queue_frames", OMNI_FIELD(live.queue_frames), 1, 1000000, "live: whole frames queued between source and mapping; when full the oldest are dropped"),
      integer("live.wake_batch_frames", OMNI_FIELD(live.wake_batch_frames), 1, 4096, "live: the idle mapping thread wakes for this many queued frames (or after live.wake_hold_ms)"),
      number("live.wake_hold_ms", OMNI_FIELD(live.wake_hold_ms), closed(0, 100), "live: longest a frame waits for its batch before the mapping thread wakes (ms)"),
      number("live.autosave_s", OMNI_FIELD(live.autosave_s), at_least(0), "live: save the map every this many seconds while it changes (s), 0 = never"),
      number("live.pose_max_gap_s", OMNI_FIELD(live.pose_match.max_gap_s), above(0), "live: poses further apart are not interpolated between; such sweeps are dropped (s)"),
      number("live.pose_wait_s", OMNI_FIELD(live.pose_match.wait_s), at_least(0), "live: how long a sweep waits for a pose at or after its stamp (s)"),
      text("bag.radar_topic", OMNI_FIELD(bag.radar_topic), "bags: topic of the omniradar/RadarEcho messages (read and --record)"),
      text("bag.odom_topic", OMNI_FIELD(bag.odom_topic), "bags: topic of the nav_msgs/Odometry (odom -> base_footprint)"),
      text("bag.tf_topic", OMNI_FIELD(bag.tf_topic), "bags: topic of the tf2_msgs/TFMessage carrying the map -> odom correction"),
      text("bag.map_topic", OMNI_FIELD(bag.map_topic), "bags: topic of the lidar map (nav_msgs/OccupancyGrid) compared with the radar map"),
      text("bag.map_frame", OMNI_FIELD(bag.map_frame), "bags: parent frame of the correction in /tf (the world frame)"),
      text("bag.odom_frame", OMNI_FIELD(bag.odom_frame), "bags: odometry frame: child of the correction, parent of the odometry"),
      number("bag.odom_duplicate_window_s", OMNI_FIELD(bag.odom_duplicate_window_s), closed(0, 1), "bags: odometry repeating the previous pose within this time is dropped (s)"),
      integer("radar.usb.n_sweeps", OMNI_FIELD(usb.n_sweeps), 1, 50, "usb: sweeps per acquisition, back to back (one message each)"),
      text("radar.usb.ric_config", OMNI_FIELD(usb.ric_config), "usb: RIC configuration, 19 bytes as hex (other characters separate them)"),
      file_path("radar.usb.vco_table_file", OMNI_FIELD(usb.vco_table_file), "usb: VCO tuning curve, 2-4096 volts in [0, 3] ('#' comments); \"\" = the 4094-value triangle"),
      integer("radar.usb.vco_enable_mask", OMNI_FIELD(usb.vco_enable_mask), 1, 3, "usb: VCO tuning outputs driven: 1 VTUNE1, 2 VTUNE2, 3 both"),
      number("radar.usb.timeout_s", OMNI_FIELD(usb.timeout_s), left_open(0, 60), "usb: a register reply or a sweep not complete within this is a timeout (s)"),
      number("radar.usb.reset_hold_s", OMNI_FIELD(usb.reset_hold_s), closed(0, 10), "usb: the radar is held in reset this long at start-up (s)"),
      number("radar.usb.reconnect_min_s", OMNI_FIELD(usb.reconnect_min_s), left_open(0, 60), "usb: first wait after losing the kit; doubles per failed attempt (s)"),
      number("radar.usb.reconnect_max_s", OMNI_FIELD(usb.reconnect_max_s), left_open(0, 600), "usb: longest wait between reconnection attempts (s)"),
  };
  return table;
}

// A rule between keys. The error names the key among `keys` that the user set last.
struct Rule {
  std::vector<std::string> keys;
  std::string text;  // for --help
  std::function<std::optional<std::string>(const AppConfig&)> violation;
};

template <class GetA, class GetB>
Rule ordered(std::string a, GetA get_a, std::string op, std::string b, GetB get_b) {
  std::string text = a + " " + op + " " + b;
  return {{a, b}, text, [=](const AppConfig& c) -> std::optional<std::string> {
            const double va = get_a(c), vb = get_b(c);
            if (op == "<" ? va < vb : va <= vb) return std::nullopt;
            return a + " (" + fmt(va) + ") must be " + op + " " + b + " (" + fmt(vb) + ")";
          }};
}

Rule for_sim_sources(Rule r) {
  r.text += " (sim: sources)";
  r.violation = [v = r.violation](const AppConfig& c) -> std::optional<std::string> {
    return c.source_uri.starts_with("sim:") ? v(c) : std::nullopt;
  };
  return r;
}

const std::vector<Rule>& rules() {
  static const std::vector<Rule> table = {
      for_sim_sources(ordered("radar.t_sweep_s", OMNI_FIELD(radar.t_sweep_s), "<=", "sim.sweep_period_s", OMNI_FIELD(sim.sweep_period_s))),
      {{"radar.rx_spacing_m", "radar.carrier_hz"}, "radar.rx_spacing_m < half the wavelength c / (2 radar.carrier_hz)",
       [](const AppConfig& c) -> std::optional<std::string> {
         const double half = c.radar.wavelength_m() / 2.0;
         if (c.radar.rx_spacing_m < half) return std::nullopt;
         return "radar.rx_spacing_m (" + fmt(c.radar.rx_spacing_m) + ") must be < half the wavelength (" +
                fmt(half) + "), or the direction of arrival is ambiguous";
       }},
      ordered("doppler.d_mute_m", OMNI_FIELD(doppler.d_mute_m), "<", "radar.max_range_m", OMNI_FIELD(radar.max_range_m)),
      ordered("map.clamp_min", OMNI_FIELD(map.clamp_min), "<", "map.clamp_max", OMNI_FIELD(map.clamp_max)),
      ordered("map.clamp_min", OMNI_FIELD(map.clamp_min), "<", "map.occupancy_thresh", OMNI_FIELD(map.occupancy_thresh)),
      ordered("map.occupancy_thresh", OMNI_FIELD(map.occupancy_thresh), "<", "map.clamp_max", OMNI_FIELD(map.clamp_max)),
      ordered("map.slice_z_min_m", OMNI_FIELD(map.slice_z_min_m), "<", "map.slice_z_max_m", OMNI_FIELD(map.slice_z_max_m)),
      ordered("map.slice_free_thresh", OMNI_FIELD(map.slice_free_thresh), "<", "map.slice_occupied_thresh", OMNI_FIELD(map.slice_occupied_thresh)),
      ordered("radar.usb.reconnect_min_s", OMNI_FIELD(usb.reconnect_min_s), "<=", "radar.usb.reconnect_max_s", OMNI_FIELD(usb.reconnect_max_s)),
      {{"radar.usb.ric_config"}, "radar.usb.ric_config holds exactly 19 bytes as hex",
       [](const AppConfig& c) -> std::optional<std::string> {
         try {
           usb::parse_ric_config(c.usb.ric_config);
           return std::nullopt;
         } catch (const std::invalid_argument& e) {
           return e.what();
         }
       }},
  };
  return table;
}

#undef OMNI_FIELD

const KeySpec* find_key(const std::string& path) {
  const auto& k = keys();
  const auto it = std::find_if(k.begin(), k.end(), [&](const KeySpec& s) { return s.path == path; });
  return it == k.end() ? nullptr : &*it;
}

// Every proper prefix of a key path: "radar", "radar.mount", ...
const std::set<std::string>& sections() {
  static const std::set<std::string> all = [] {
    std::set<std::string> s;
    for (const KeySpec& k : keys())
      for (auto dot = k.path.find('.'); dot != std::string::npos; dot = k.path.find('.', dot + 1))
        s.insert(k.path.substr(0, dot));
    return s;
  }();
  return all;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diag = up;
    }
  }
  return row.back();
}

std::string last_segment(const std::string& path) { return path.substr(path.rfind('.') + 1); }

// "unknown key", with the nearest known key (or section) when it is close or ends alike.
ConfigError unknown_key(const std::string& file, const std::string& path, bool from_override) {
  std::vector<std::string> candidates;
  for (const KeySpec& k : keys()) candidates.push_back(k.path);
  if (!from_override) candidates.insert(candidates.end(), sections().begin(), sections().end());
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, path.size() / 5) + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = last_segment(c) == last_segment(path) ? 0 : edit_distance(path, c);
    if (d < best_d) best_d = d, best = c;
  }
  return {file, path, "unknown key" + (best.empty() ? "" : " (did you mean " + best + "?)"), from_override};
}

YAML::Node read_yaml(const fs::path& file, const std::string& name) {
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw ConfigError(name, "", "cannot read the configuration: is a directory");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(name, "", "cannot read the configuration: "s + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw ConfigError(name, "", "line " + std::to_string(e.mark.line + 1) + ", column " +
                                    std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
  if (!root.IsNull() && !root.IsMap())
    throw ConfigError(name, "", "expected a map of sections at the top level, got " + shown(root));
  return root;
}

// Walks a YAML map into dotted paths; every key must be known, every section a map.
void flatten(const YAML::Node& map, const std::string& prefix, const fs::path& base,
             const std::string& file, Flat& out) {
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) throw ConfigError(file, prefix, "keys must be plain names");
    const std::string path = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    if (find_key(path)) {
      if (!out.emplace(path, Entry{kv.second, false, base}).second) throw ConfigError(file, path, "duplicate key");
    } else if (sections().count(path)) {
      if (kv.second.IsMap()) flatten(kv.second, path, base, file, out);
      else if (!kv.second.IsNull())
        throw ConfigError(file, path, "expected a section (a map of keys), got " + shown(kv.second));
    } else {
      throw unknown_key(file, path, false);
    }
  }
}

void add_override(const std::string& ov, const std::string& file, Flat& out) {
  const auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError(file, ov, "an override must be KEY=VALUE", true);
  const std::string key = ov.substr(0, eq);
  if (!find_key(key)) {
    if (sections().count(key)) throw ConfigError(file, key, "is a section, not a key; set its keys one by one", true);
    throw unknown_key(file, key, true);
  }
  YAML::Node value;
  try {
    value = YAML::Load(ov.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ConfigError(file, key, "value is not valid YAML: " + e.msg, true);
  }
  out[key] = Entry{value, true, {}};
}

void check_rules(const AppConfig& cfg, const Flat& given, const std::string& file) {
  for (const Rule& r : rules()) {
    const auto message = r.violation(cfg);
    if (!message) continue;
    const std::string* blamed = &r.keys.front();
    int best = 0;  // 0 default, 1 from the file, 2 from an override
    for (const std::string& k : r.keys) {
      const auto it = given.find(k);
      const int rank = it == given.end() ? 0 : it->second.from_override ? 2 : 1;
      if (rank > best) best = rank, blamed = &k;
    }
    throw ConfigError(file, *blamed, *message, best == 2);
  }
}

}  // namespace

ConfigError::ConfigError(std::string file, std::string key, const std::string& message, bool from_override)
    : std::runtime_error(compose(file, key, message, from_override)),
      file_(std::move(file)),
      key_(std::move(key)),
      from_override_(from_override) {}

namespace {

// The defaults with the `given` values (from `name`) and then `overrides` set, rules checked.
AppConfig configure(Flat given, const std::vector<std::string>& overrides, const std::string& name) {
  for (const std::string& ov : overrides) add_override(ov, name, given);
  AppConfig cfg;
  for (const KeySpec& k : keys())
    if (const auto it = given.find(k.path); it != given.end()) k.set(cfg, Ctx{name, k.path, it->second});
  check_rules(cfg, given, name);
  return cfg;
}

}  // namespace

AppConfig load_config(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  const std::string name = file.string();
  Flat given;
  flatten(read_yaml(file, name), "", file.parent_path(), name, given);
  return configure(std::move(given), overrides, name);
}

AppConfig load_default_config(const std::vector<std::string>& overrides) {
  return configure({}, overrides, "(built-in defaults)");
}

std::string config_keys_help() {
  const AppConfig defaults;
  std::size_t width = 0;
  for (const KeySpec& k : keys()) width = std::max(width, k.path.size());
  std::string out;
  for (const KeySpec& k : keys())
    out += "  " + k.path + std::string(width + 2 - k.path.size(), ' ') + k.type + ", default " +
           k.show(defaults) + ": " + k.help + "\n";
  out += "Rules between keys:\n";
  for (const Rule& r : rules()) out += "  " + r.text + "\n";
  return out;
}

}  // namespace omni
