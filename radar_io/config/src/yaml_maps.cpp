// Maps against a key table: files, nesting into dotted paths, unknown keys with their hint,
// overrides, required keys.
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string_view>

#include "radar_io/config/yaml_keys.hpp"

namespace omni {

namespace {

std::string shown(const YAML::Node& n) {
  if (n.IsNull()) return "an empty value";
  if (n.IsMap()) return "a map";
  if (n.IsSequence()) return "a list";
  return "'" + n.Scalar() + "'";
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

std::string last_segment(const std::string& path) {
  return path.substr(path.rfind('.') + 1);
}

// The nearest known key (or section) to `path` when it is close or ends alike, or "".
std::string nearest(const KeySet& keys, const std::string& path, bool with_sections) {
  std::vector<std::string> candidates;
  for (const KeyInfo& k : keys.keys()) candidates.push_back(k.path);
  if (with_sections) candidates.insert(candidates.end(), keys.sections().begin(), keys.sections().end());
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, path.size() / 5) + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = last_segment(c) == last_segment(path) ? 0 : edit_distance(path, c);
    if (d < best_d) best_d = d, best = c;
  }
  return best;
}

}  // namespace

KeyError unknown_key(const KeySet& keys, const std::string& path, const KeySource& source, bool from_override) {
  if (source.syntax == Syntax::Yaml) {
    std::string list;
    for (const KeyInfo& k : keys.keys()) list += (list.empty() ? "" : ", ") + k.path;
    return {source.file, source.full(path), "unknown key (allowed: " + list + ")", from_override};
  }
  const std::string best = nearest(keys, path, !from_override);
  return {source.file, source.full(path), "unknown key" + (best.empty() ? "" : " (did you mean " + best + "?)"),
          from_override};
}

YAML::Node read_yaml_file(const std::filesystem::path& file, const std::string& name) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw KeyError(name, "", "cannot read the configuration: is a directory");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw KeyError(name, "", std::string("cannot read the configuration: ") + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw KeyError(name, "",
                   "line " + std::to_string(e.mark.line + 1) + ", column " + std::to_string(e.mark.column + 1) +
                       ": YAML syntax error: " + e.msg);
  }
  if (!root.IsNull() && !root.IsMap())
    throw KeyError(name, "", "expected a map of sections at the top level, got " + shown(root));
  return root;
}

namespace {

void flatten_at(const YAML::Node& map, const std::string& prefix, const KeySet& keys, const KeySource& source,
                const std::filesystem::path& base_dir, Given& out) {
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) throw KeyError(source.file, source.full(prefix), "keys must be plain names");
    const std::string path = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    if (keys.find(path)) {
      if (!out.emplace(path, Entry{kv.second, false, base_dir}).second)
        throw KeyError(source.file, source.full(path), "duplicate key");
    } else if (keys.is_section(path)) {
      if (kv.second.IsMap())
        flatten_at(kv.second, path, keys, source, base_dir, out);
      else if (source.syntax == Syntax::Yaml)
        throw KeyError(source.file, source.full(path), "must be a map of keys");
      else if (!kv.second.IsNull())
        throw KeyError(source.file, source.full(path), "expected a section (a map of keys), got " + shown(kv.second));
    } else {
      throw unknown_key(keys, path, source, false);
    }
  }
}

}  // namespace

void flatten(const YAML::Node& map, const KeySet& keys, const KeySource& source, const std::filesystem::path& base_dir,
             Given& out) {
  if (source.syntax == Syntax::Yaml && !map.IsMap()) throw KeyError(source.file, source.where, "must be a map of keys");
  flatten_at(map, "", keys, source, base_dir, out);
}

void add_override(const std::string& ov, const KeySet& keys, const std::string& file, Given& given) {
  const auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0) throw KeyError(file, ov, "an override must be KEY=VALUE", true);
  const std::string key = ov.substr(0, eq);
  if (!keys.find(key)) {
    if (keys.is_section(key)) throw KeyError(file, key, "is a section, not a key; set its keys one by one", true);
    throw unknown_key(keys, key, KeySource{file, "", Syntax::Plain}, true);
  }
  YAML::Node value;
  try {
    value = YAML::Load(ov.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw KeyError(file, key, "value is not valid YAML: " + e.msg, true);
  }
  given[key] = Entry{value, true, {}};
}

void check_required(const KeySet& keys, const Given& given, const KeySource& source) {
  for (const KeyInfo& k : keys.keys())
    if (k.required && !given.count(k.path)) throw KeyError(source.file, source.full(k.path), "missing required key");
}

}  // namespace omni
