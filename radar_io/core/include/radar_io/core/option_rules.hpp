#pragma once
// Rules between keys, checking a whole options struct against its table (a module's validate()),
// and nesting a module's table under its section of a bigger struct (the application's).

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "radar_io/core/option_keys.hpp"

namespace omni::keys {

// "a OP b" with OP "<" or "<=" between two numbers of T; violation "a (va) must be OP b (vb)".
template <class T, class GetA, class GetB>
OptionRule<T> ordered(std::string a, GetA get_a, std::string op, std::string b, GetB get_b) {
  return {{a, b},
          [=](const std::string& p) { return p + a + " " + op + " " + p + b; },
          [=](const T& o, const std::string& p) -> std::optional<std::string> {
            const double va = get_a(o), vb = get_b(o);
            if (op == "<" ? va < vb : va <= vb) return std::nullopt;
            return p + a + " (" + format_key_number(va) + ") must be " + op + " " + p + b + " (" +
                   format_key_number(vb) + ")";
          }};
}

// Checks every key's range, then every rule, of `options`; throws std::invalid_argument
// "PREFIXKEY: message" (a rule's message names its keys itself) at the first violation.
template <class T>
void check_options(const T& options, const OptionKeys<T>& keys, const OptionRules<T>& rules,
                   const std::string& prefix) {
  for (const OptionKey<T>& k : keys)
    if (const auto message = k.check(options)) throw std::invalid_argument(prefix + k.info.path + ": " + *message);
  for (const OptionRule<T>& r : rules)
    if (const auto message = r.violation(options, prefix)) {
      const std::string key = prefix + r.keys.front();
      throw std::invalid_argument(message->starts_with(key) ? *message : key + ": " + *message);
    }
}

// `keys` of a member M of App (`get` returns it), with paths under `prefix` and help after
// `help_prefix`; `renames` maps a relative path to a full one instead ("inverted" ->
// "radar.inverted").
template <class App, class M, class Get>
void nest(OptionKeys<App>& out, const std::string& prefix, const OptionKeys<M>& keys, Get get,
          const std::string& help_prefix = "", const std::map<std::string, std::string>& renames = {}) {
  for (const OptionKey<M>& k : keys) {
    OptionKey<App> n;
    n.info = k.info;
    const auto renamed = renames.find(k.info.path);
    n.info.path = renamed == renames.end() ? prefix + k.info.path : renamed->second;
    n.info.help = help_prefix + k.info.help;
    n.assign = [get, a = k.assign](App& c, const KeyValue& v, const std::filesystem::path& base) {
      a(get(c), v, base);
    };
    n.show = [get, s = k.show](const App& c) { return s(get(c)); };
    n.check = [get, ch = k.check](const App& c) { return ch(get(c)); };
    out.push_back(std::move(n));
  }
}

// `rules` of a member M of App, with key paths under `prefix`.
template <class App, class M, class Get>
void nest(OptionRules<App>& out, const std::string& prefix, const OptionRules<M>& rules, Get get) {
  for (const OptionRule<M>& r : rules) {
    OptionRule<App> n;
    for (const std::string& k : r.keys) n.keys.push_back(prefix + k);
    n.text = [prefix, t = r.text](const std::string& p) { return t(p + prefix); };
    n.violation = [prefix, get, v = r.violation](const App& c, const std::string& p) { return v(get(c), p + prefix); };
    out.push_back(std::move(n));
  }
}

}  // namespace omni::keys
