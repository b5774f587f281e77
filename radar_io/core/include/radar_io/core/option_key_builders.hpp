#pragma once
// Builders of OptionKey (radar_io/core/option_keys.hpp), one per kind. `get` is the member a key
// fills, as a lambda taking the options by (const or non-const) reference: OMNI_KEY_FIELD(m).

#include <string>
#include <utility>
#include <vector>

#include "radar_io/core/option_keys.hpp"

// The member `m` of an options struct, for the builders below.
#define OMNI_KEY_FIELD(m) \
  [](auto& o_) -> auto& { \
    return o_.m;          \
  }

namespace omni::keys {

inline KeyInfo info(std::string path, KeyKind kind, std::string type, std::string help) {
  KeyInfo i;
  i.path = std::move(path);
  i.kind = kind;
  i.type = std::move(type);
  i.help = std::move(help);
  return i;
}

// A number in `r`.
template <class T, class Get>
OptionKey<T> number(std::string path, Get get, KeyRange r, std::string help) {
  KeyInfo i = info(std::move(path), KeyKind::Number, r.unbounded() ? "number" : "number " + r.str(), std::move(help));
  i.range = r;
  return {std::move(i), [get](T& o, const KeyValue& v, const auto&) { get(o) = std::get<double>(v); },
          [get](const T& o) { return format_key_number(get(o)); },
          [get, r](const T& o) -> std::optional<std::string> {
            if (r.contains(get(o))) return std::nullopt;
            return r.violation(format_key_number(get(o)));
          }};
}

// An integer in [lo, hi].
template <class T, class Get>
OptionKey<T> integer(std::string path, Get get, int lo, int hi, std::string help) {
  const KeyRange r = key_range::closed(lo, hi);
  KeyInfo i = info(std::move(path), KeyKind::Integer, "integer " + r.str(), std::move(help));
  i.range = r;
  return {std::move(i),
          [get](T& o, const KeyValue& v, const auto&) { get(o) = static_cast<int>(std::get<long long>(v)); },
          [get](const T& o) { return std::to_string(get(o)); },
          [get, r](const T& o) -> std::optional<std::string> {
            if (r.contains(get(o))) return std::nullopt;
            return r.violation(std::to_string(get(o)));
          }};
}

// A non-negative 64-bit integer (seeds).
template <class T, class Get>
OptionKey<T> count(std::string path, Get get, std::string help) {
  return {info(std::move(path), KeyKind::Count, "integer >= 0", std::move(help)),
          [get](T& o, const KeyValue& v, const auto&) { get(o) = std::get<std::uint64_t>(v); },
          [get](const T& o) { return std::to_string(get(o)); }, [](const T&) { return std::optional<std::string>(); }};
}

// A list of numbers, each in `r`, e.g. [-60, -30, 0, 30, 60]; `size` 0 = any length.
template <class T, class Get>
OptionKey<T> number_list(std::string path, Get get, KeyRange r, std::string help, std::size_t size = 0) {
  KeyInfo i = info(std::move(path), KeyKind::NumberList, "list of numbers " + r.str(), std::move(help));
  i.range = r;
  i.list_size = size;
  return {std::move(i), [get](T& o, const KeyValue& v, const auto&) { get(o) = std::get<std::vector<double>>(v); },
          [get](const T& o) {
            std::string out = "[";
            for (double v : get(o)) out += (out.size() > 1 ? ", " : "") + format_key_number(v);
            return out + "]";
          },
          [get, r](const T& o) -> std::optional<std::string> {
            for (double v : get(o))
              if (!r.contains(v)) return r.violation(format_key_number(v));
            return std::nullopt;
          }};
}

// true or false.
template <class T, class Get>
OptionKey<T> flag(std::string path, Get get, std::string help) {
  return {info(std::move(path), KeyKind::Flag, "bool", std::move(help)),
          [get](T& o, const KeyValue& v, const auto&) { get(o) = std::get<bool>(v); },
          [get](const T& o) -> std::string { return get(o) ? "true" : "false"; },
          [](const T&) { return std::optional<std::string>(); }};
}

// One of `names` -> enum E.
template <class T, class E, class Get>
OptionKey<T> choice(std::string path, Get get, std::vector<std::pair<std::string, E>> names, std::string help) {
  std::string list;
  KeyInfo i = info(std::move(path), KeyKind::Choice, "", std::move(help));
  for (const auto& [name, value] : names) {
    list += (list.empty() ? "" : "|") + name;
    i.names.push_back(name);
  }
  i.type = list;
  return {std::move(i),
          [get, names](T& o, const KeyValue& v, const auto&) {
            get(o) = names[static_cast<std::size_t>(std::get<long long>(v))].second;
          },
          [get, names](const T& o) {
            for (const auto& [name, value] : names)
              if (value == get(o)) return name;
            return std::string("?");
          },
          [](const T&) { return std::optional<std::string>(); }};
}

// A string; `non_empty` rejects "".
template <class T, class Get>
OptionKey<T> text(std::string path, Get get, std::string help) {
  return {info(std::move(path), KeyKind::Text, "string", std::move(help)),
          [get](T& o, const KeyValue& v, const auto&) { get(o) = std::get<std::string>(v); },
          [get](const T& o) { return "\"" + get(o) + "\""; }, [](const T&) { return std::optional<std::string>(); }};
}

// A file path, "" = none; a relative path from a file is taken from the file's folder.
template <class T, class Get>
OptionKey<T> file_path(std::string path, Get get, std::string help) {
  return {info(std::move(path), KeyKind::Path, "path", std::move(help)),
          [get](T& o, const KeyValue& v, const auto&) { get(o) = std::get<std::string>(v); },
          [get](const T& o) { return "\"" + get(o) + "\""; }, [](const T&) { return std::optional<std::string>(); }};
}

// A string that `parse(options, text, base_dir)` stores (throwing std::invalid_argument when
// it is wrong); shown as `show(options)`.
template <class T, class Parse, class Show>
OptionKey<T> custom(std::string path, std::string type, Parse parse, Show show, std::string help) {
  return {
      info(std::move(path), KeyKind::Custom, std::move(type), std::move(help)),
      [parse](T& o, const KeyValue& v, const std::filesystem::path& base) { parse(o, std::get<std::string>(v), base); },
      show, [](const T&) { return std::optional<std::string>(); }};
}

// Any YAML value, read by the caller (a nested list or map, a type tag); nothing is stored.
template <class T>
OptionKey<T> node(std::string path, std::string help) {
  return {info(std::move(path), KeyKind::Node, "node", std::move(help)), [](T&, const KeyValue&, const auto&) {},
          [](const T&) { return std::string(); }, [](const T&) { return std::optional<std::string>(); }};
}

// `key` made required (a file must give it).
template <class T>
OptionKey<T> required(OptionKey<T> key) {
  key.info.required = true;
  return key;
}

}  // namespace omni::keys
