#include "radar_io/config/key_error.hpp"

#include <utility>

#include "radar_io/config/key_set.hpp"

namespace omni {

namespace {

std::string compose(const std::string& file, const std::string& key, const std::string& message, bool from_override) {
  std::string s = file + ": ";
  if (!key.empty()) s += (from_override ? "--set " : "") + key + ": ";
  return s + message;
}

}  // namespace

KeyError::KeyError(std::string file, std::string key, std::string message, bool from_override)
    : std::runtime_error(compose(file, key, message, from_override)),
      file_(std::move(file)),
      key_(std::move(key)),
      message_(std::move(message)),
      from_override_(from_override) {}

KeySet::KeySet(std::vector<KeyInfo> keys) : keys_(std::move(keys)) {
  for (const KeyInfo& k : keys_)
    for (auto dot = k.path.find('.'); dot != std::string::npos; dot = k.path.find('.', dot + 1))
      sections_.insert(k.path.substr(0, dot));
}

const KeyInfo* KeySet::find(const std::string& path) const {
  for (const KeyInfo& k : keys_)
    if (k.path == path) return &k;
  return nullptr;
}

}  // namespace omni
