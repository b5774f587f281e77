#pragma once
// Strict reading of one YAML map for the scene loader: every key must be known, every value of
// the right type; failures throw SceneError naming the file and the key path. Private header.

#include <initializer_list>
#include <string>

#include <yaml-cpp/yaml.h>

#include "radar_io/core/types.hpp"

namespace omni {

class MapReader {
 public:
  // `path` is the key path of this map ("" for the document root). Throws unless `node` is a
  // map whose keys all appear in `allowed`.
  MapReader(const YAML::Node& node, const std::string& file, std::string path,
            std::initializer_list<const char*> allowed);

  bool has(const char* key) const;
  YAML::Node child(const char* key) const { return node_[key]; }
  // Required values (throw when missing or of the wrong type).
  double number(const char* key) const;
  std::string text(const char* key) const;
  Vec2 xy(const char* key) const;  // a sequence [x, y]
  // Optional values.
  double number_or(const char* key, double fallback) const;
  std::string text_or(const char* key, const std::string& fallback) const;
  bool flag_or(const char* key, bool fallback) const;

  // "path.key", or "key" at the root.
  std::string key_path(const char* key) const;
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  [[noreturn]] void fail(const char* key, const std::string& message) const;

 private:
  YAML::Node required(const char* key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
};

// Throws SceneError "file: key_path: message"; key_path "" reads as "(root)".
[[noreturn]] void scene_fail(const std::string& file, const std::string& key_path,
                             const std::string& message);

// Formats a number for messages ("-0.1", "2").
std::string format_number(double v);

}  // namespace omni
