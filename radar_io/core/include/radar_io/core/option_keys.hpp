#pragma once
// Declarations of configuration keys, written once beside each module's options struct: a key
// is a path relative to the module's section, a typed accessor of the member, a kind, one range
// and its help text. Plain C++ (no YAML): the engine that reads files is radar_io/config.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace omni {

// Allowed values of a number: an interval with open or closed ends (infinite = unbounded).
struct KeyRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;

  bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
  bool unbounded() const { return lo == -std::numeric_limits<double>::infinity() && !has_hi(); }
  bool has_hi() const { return hi != std::numeric_limits<double>::infinity(); }
  // "(0.001, 1]", "> 0", ">= 0".
  std::string str() const;
  // "must be in (0.001, 1] (got TEXT)" / "must be > 0 (got TEXT)".
  std::string violation(const std::string& got) const;
};

namespace key_range {
inline KeyRange any() {
  return {};
}
inline KeyRange above(double lo) {
  return {lo, std::numeric_limits<double>::infinity(), true, false};
}
inline KeyRange at_least(double lo) {
  return {lo, std::numeric_limits<double>::infinity(), false, false};
}
inline KeyRange open(double lo, double hi) {
  return {lo, hi, true, true};
}
inline KeyRange left_open(double lo, double hi) {
  return {lo, hi, true, false};
}
inline KeyRange closed(double lo, double hi) {
  return {lo, hi, false, false};
}
}  // namespace key_range

// Shortest text that reads back as v; plain decimals (0.0005, 25000000) unless very long.
std::string format_key_number(double v);

// What a key's value is. Node: any YAML value the caller reads itself (nested lists, a type tag).
enum class KeyKind { Number, Integer, Count, Flag, Text, Path, Choice, NumberList, Custom, Node };

// A value after type and range checks: Number double; Integer and Choice (index into names)
// long long; Count uint64; Flag bool; Text, Path (already resolved) and Custom string;
// NumberList vector; Node nothing (monostate).
using KeyValue = std::variant<std::monostate, double, long long, std::uint64_t, bool, std::string, std::vector<double>>;

// The untyped part of a key: what the engine checks.
struct KeyInfo {
  std::string path;  // dotted, relative to the table's section ("cfar.pfa")
  KeyKind kind = KeyKind::Number;
  KeyRange range;                  // Number, Integer, NumberList
  std::vector<std::string> names;  // Choice: the accepted names
  std::size_t list_size = 0;       // NumberList: exact length, 0 = any
  std::string type;                // for help: "number (0, 1]", "bool", "a|b", ...
  std::string help;
  bool required = false;  // a file must give it
};

// One key of options struct T.
template <class T>
struct OptionKey {
  KeyInfo info;
  // Stores a checked value of info.kind into `options`; relative paths are against `base_dir`.
  // May throw std::invalid_argument (custom parsers): the message is reported at the key.
  std::function<void(T& options, const KeyValue& value, const std::filesystem::path& base_dir)> assign;
  // The current value as help shows it ("0.025", "true", "\"maps/out\"").
  std::function<std::string(const T&)> show;
  // The range violation of the current value ("must be in ..."), or none.
  std::function<std::optional<std::string>(const T&)> check;
};

template <class T>
using OptionKeys = std::vector<OptionKey<T>>;

// A rule between keys of T. keys are relative paths; the reader blames the one set last.
template <class T>
struct OptionRule {
  std::vector<std::string> keys;
  // The rule for help, with every key path under `prefix` ("map.clamp_min < map.clamp_max").
  std::function<std::string(const std::string& prefix)> text;
  // The message when `options` break the rule, key paths under `prefix`; none when they keep it.
  std::function<std::optional<std::string>(const T& options, const std::string& prefix)> violation;
};

template <class T>
using OptionRules = std::vector<OptionRule<T>>;

}  // namespace omni
