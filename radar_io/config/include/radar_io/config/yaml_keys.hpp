#pragma once
// The YAML key engine: reads maps strictly against the key tables the modules declare
// (radar_io/core/option_keys.hpp): unknown keys (with a hint), wrong types, out-of-range values,
// missing required keys and --set overrides are KeyError naming the file and the key path.

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

#include "radar_io/config/key_error.hpp"
#include "radar_io/config/key_set.hpp"
#include "radar_io/core/option_keys.hpp"

namespace omni {

// How scalars are read and errors worded.
// Plain (the application's configuration): numbers and booleans unquoted, booleans true / false,
// strings non-empty; an unknown key gets a "did you mean" hint.
// Yaml (scene files): yaml-cpp's conversions (quoted numbers, yes / no); an unknown key lists the
// allowed ones; a map that is none is "must be a map of keys".
enum class Syntax { Plain, Yaml };

// Where the values of one map come from: the file, the key path of the map in it ("" = the
// root, "objects[2]"), and the syntax.
struct KeySource {
  std::string file;
  std::string where;
  Syntax syntax = Syntax::Plain;
  // The full key path of `key` in the file ("objects[2].radius_m").
  std::string full(const std::string& key) const { return where.empty() ? key : where + "." + key; }
};

// One given value: its node, whether it came from --set, and the folder relative paths in it are
// taken against ("" = the current folder).
struct Entry {
  YAML::Node node;
  bool from_override = false;
  std::filesystem::path base_dir;
};
using Given = std::map<std::string, Entry>;  // relative dotted key path -> value

// Reads a YAML file whose top level is a map (or empty); errors name `name` as the file.
YAML::Node read_yaml_file(const std::filesystem::path& file, const std::string& name);

// Walks `map` into `out` by dotted paths of `keys`: every key known, every section a map, no
// key twice. Relative paths in its values are against `base_dir`.
void flatten(const YAML::Node& map, const KeySet& keys, const KeySource& source, const std::filesystem::path& base_dir,
             Given& out);

// Adds one --set override "KEY=VALUE" (VALUE YAML) to `given`, replacing a value from the file.
void add_override(const std::string& override_text, const KeySet& keys, const std::string& file, Given& given);

// Throws unless every required key of `keys` is in `given` ("missing required key").
void check_required(const KeySet& keys, const Given& given, const KeySource& source);

// The value of `entry` for `key`, type- and range-checked (Path resolved against its base_dir).
KeyValue parse_value(const KeyInfo& key, const Entry& entry, const KeySource& source);

// The "unknown key" error for `path` (a full path), with the hint of `source.syntax`.
KeyError unknown_key(const KeySet& keys, const std::string& path, const KeySource& source, bool from_override);

// Stores every given key of `table` into `options`, in the table's order.
template <class T>
void assign(const OptionKeys<T>& table, const Given& given, const KeySource& source, T& options) {
  for (const OptionKey<T>& k : table) {
    const auto it = given.find(k.info.path);
    if (it == given.end()) continue;
    const KeyValue value = parse_value(k.info, it->second, source);
    try {
      k.assign(options, value, it->second.base_dir);
    } catch (const std::invalid_argument& e) {
      throw KeyError(source.file, source.full(k.info.path), e.what(), it->second.from_override);
    }
  }
}

// Reads the map `node` into `options` (keys not given keep their values) and returns what was
// given (Node keys are read from there by the caller).
template <class T>
Given read_map(const YAML::Node& node, const OptionKeys<T>& table, const KeySource& source, T& options) {
  const KeySet keys = KeySet::of(table);
  Given given;
  flatten(node, keys, source, {}, given);
  check_required(keys, given, source);
  assign(table, given, source, options);
  return given;
}

// Throws at the first broken rule, naming the rule's key that was set last (an override over the
// file over a default). Key paths are relative to `source.where`.
template <class T>
void check_rules(const T& options, const OptionRules<T>& rules, const Given& given, const KeySource& source) {
  for (const OptionRule<T>& r : rules) {
    const auto message = r.violation(options, "");
    if (!message) continue;
    const std::string* blamed = &r.keys.front();
    int best = 0;  // 0 default, 1 from the file, 2 from an override
    for (const std::string& k : r.keys) {
      const auto it = given.find(k);
      const int rank = it == given.end() ? 0 : it->second.from_override ? 2 : 1;
      if (rank > best) best = rank, blamed = &k;
    }
    throw KeyError(source.file, source.full(*blamed), *message, best == 2);
  }
}

}  // namespace omni
