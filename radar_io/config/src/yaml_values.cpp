// One value of a key: type checks, ranges, the two syntaxes' wording.
#include <charconv>
#include <cmath>
#include <sstream>
#include <string_view>

#include "radar_io/config/yaml_keys.hpp"

namespace omni {

namespace {

struct At {
  const KeySource& source;
  std::string key;  // full path
  const Entry& entry;
  [[noreturn]] void fail(const std::string& message) const {
    throw KeyError(source.file, key, message, entry.from_override);
  }
  bool plain() const { return source.syntax == Syntax::Plain; }
};

std::string shown(const YAML::Node& n) {
  if (n.IsNull()) return "an empty value";
  if (n.IsMap()) return "a map";
  if (n.IsSequence()) return "a list";
  return "'" + n.Scalar() + "'";
}

// Plain: the text of an unquoted scalar (numbers and booleans must not be quoted).
const std::string& plain_scalar(const At& x, const std::string& expected) {
  const YAML::Node& n = x.entry.node;
  if (!n.IsScalar() || n.Tag() != "?")
    x.fail("expected " + expected + ", got " + shown(n) + (n.IsScalar() ? " (quoted: a string)" : ""));
  return n.Scalar();
}

std::string stream_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

double number(const At& x) {
  const YAML::Node& n = x.entry.node;
  if (!x.plain()) {
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
      x.fail("expected a finite number (got '" +
             (n.IsScalar() ? n.Scalar() : "a " + std::string(n.IsMap() ? "map" : "sequence")) + "')");
    return v;
  }
  const std::string& s = plain_scalar(x, "a number");
  std::string_view t = s;
  if (t.starts_with('+') && !t.starts_with("+-")) t.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v))
    x.fail("expected a number, got '" + s + "'");
  return v;
}

double ranged_number(const At& x, const KeyRange& r, bool in_list) {
  const double v = number(x);
  if (r.contains(v)) return v;
  const std::string got = x.plain() ? x.entry.node.Scalar() : stream_number(v);
  if (in_list) x.fail("must be " + r.str() + " (got " + got + ")");
  x.fail(r.violation(got));
}

std::vector<double> number_list(const At& x, const KeyInfo& k) {
  const YAML::Node& n = x.entry.node;
  const bool shape_ok = n.IsSequence() && (k.list_size == 0 || n.size() == k.list_size);
  if (!shape_ok)
    x.fail(x.plain()          ? "expected a list of numbers, got " + shown(n)
           : k.list_size == 2 ? "expected [x, y]"
                              : "expected a list of numbers");
  std::vector<double> values;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const Entry item{n[i], x.entry.from_override, x.entry.base_dir};
    if (!x.plain() && k.list_size == 2) {
      double v = 0.0;
      if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], v) || !std::isfinite(v))
        x.fail("expected [x, y] of finite numbers");
    }
    values.push_back(ranged_number(At{x.source, x.key + "[" + std::to_string(i) + "]", item}, k.range, true));
  }
  return values;
}

template <class Int>
Int integer(const At& x, const std::string& expected) {
  const std::string& s = plain_scalar(x, expected);
  Int v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) x.fail("expected " + expected + ", got '" + s + "'");
  return v;
}

bool flag(const At& x) {
  if (!x.plain()) {
    bool v = false;
    if (!x.entry.node.IsScalar() || !YAML::convert<bool>::decode(x.entry.node, v)) x.fail("expected true or false");
    return v;
  }
  const std::string& s = plain_scalar(x, "true or false");
  if (s != "true" && s != "false") x.fail("expected true or false, got '" + s + "'");
  return s == "true";
}

std::string text(const At& x) {
  const YAML::Node& n = x.entry.node;
  if (!x.plain()) {
    if (!n.IsScalar()) x.fail("expected a string");
    return n.Scalar();
  }
  if (n.IsNull()) return "";
  if (!n.IsScalar()) x.fail("expected a string, got " + shown(n));
  return n.Scalar();
}

long long choice(const At& x, const KeyInfo& k) {
  std::string list;
  for (const std::string& name : k.names) list += (list.empty() ? "" : "|") + name;
  const std::string& s = x.plain() ? plain_scalar(x, "one of " + list) : text(x);
  for (std::size_t i = 0; i < k.names.size(); ++i)
    if (k.names[i] == s) return static_cast<long long>(i);
  x.fail("expected one of " + list + ", got '" + s + "'");
}

}  // namespace

KeyValue parse_value(const KeyInfo& key, const Entry& entry, const KeySource& source) {
  const At x{source, source.full(key.path), entry};
  switch (key.kind) {
    case KeyKind::Number:
      return ranged_number(x, key.range, false);
    case KeyKind::Integer: {
      const long long v = integer<int>(x, "an integer");
      if (!key.range.contains(static_cast<double>(v))) x.fail(key.range.violation(entry.node.Scalar()));
      return v;
    }
    case KeyKind::Count:
      return integer<std::uint64_t>(x, "a non-negative integer");
    case KeyKind::Flag:
      return flag(x);
    case KeyKind::Text: {
      std::string s = text(x);
      if (x.plain() && s.empty()) x.fail("must not be empty");
      return s;
    }
    case KeyKind::Path: {
      const std::filesystem::path p(text(x));
      const bool keep = p.empty() || p.is_absolute() || entry.base_dir.empty();
      return keep ? p.string() : (entry.base_dir / p).lexically_normal().string();
    }
    case KeyKind::Choice:
      return choice(x, key);
    case KeyKind::NumberList:
      return number_list(x, key);
    case KeyKind::Custom:
      return text(x);
    case KeyKind::Node:
      return std::monostate{};
  }
  return std::monostate{};
}

}  // namespace omni
