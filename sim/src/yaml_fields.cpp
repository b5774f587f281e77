#include "yaml_fields.hpp"

#include <cmath>
#include <sstream>
#include <utility>

#include "sim/scene.hpp"

namespace omni {

void scene_fail(const std::string& file, const std::string& key_path,
                const std::string& message) {
  throw SceneError(file + ": " + (key_path.empty() ? "(root)" : key_path) + ": " + message);
}

std::string format_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

MapReader::MapReader(const YAML::Node& node, const std::string& file, std::string path,
                     std::initializer_list<const char*> allowed)
    : node_(node), file_(file), path_(std::move(path)) {
  if (!node_.IsMap()) scene_fail(file_, path_, "must be a map of keys");
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    bool known = false;
    for (const char* a : allowed) known = known || key == a;
    if (!known) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(key.c_str(), "unknown key (allowed: " + list + ")");
    }
  }
}

std::string MapReader::key_path(const char* key) const {
  return path_.empty() ? std::string(key) : path_ + "." + key;
}

void MapReader::fail(const char* key, const std::string& message) const {
  scene_fail(file_, key_path(key), message);
}

bool MapReader::has(const char* key) const { return static_cast<bool>(node_[key]); }

YAML::Node MapReader::required(const char* key) const {
  YAML::Node value = node_[key];
  if (!value) fail(key, "missing required key");
  return value;
}

double MapReader::number(const char* key) const {
  const YAML::Node value = required(key);
  double v = 0.0;
  if (!value.IsScalar() || !YAML::convert<double>::decode(value, v) || !std::isfinite(v)) {
    fail(key, "expected a finite number (got '" + (value.IsScalar() ? value.Scalar() : "a " +
              std::string(value.IsMap() ? "map" : "sequence")) + "')");
  }
  return v;
}

std::string MapReader::text(const char* key) const {
  const YAML::Node value = required(key);
  if (!value.IsScalar()) fail(key, "expected a string");
  return value.Scalar();
}

Vec2 MapReader::xy(const char* key) const {
  const YAML::Node value = required(key);
  if (!value.IsSequence() || value.size() != 2) fail(key, "expected [x, y]");
  Vec2 out;
  for (std::size_t i = 0; i < 2; ++i) {
    double v = 0.0;
    if (!value[i].IsScalar() || !YAML::convert<double>::decode(value[i], v) || !std::isfinite(v)) {
      fail(key, "expected [x, y] of finite numbers");
    }
    out[static_cast<Eigen::Index>(i)] = v;
  }
  return out;
}

double MapReader::number_or(const char* key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

std::string MapReader::text_or(const char* key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

bool MapReader::flag_or(const char* key, bool fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node value = node_[key];
  bool v = false;
  if (!value.IsScalar() || !YAML::convert<bool>::decode(value, v)) {
    fail(key, "expected true or false");
  }
  return v;
}

}  // namespace omni
