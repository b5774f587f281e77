#pragma once
// The keys of one table as the engine sees them: their untyped descriptions and the sections
// (proper prefixes of their paths) they imply.

#include <set>
#include <string>
#include <vector>

#include "radar_io/core/option_keys.hpp"

namespace omni {

class KeySet {
 public:
  explicit KeySet(std::vector<KeyInfo> keys);
  // The untyped keys of `table`, in its order.
  template <class T>
  static KeySet of(const OptionKeys<T>& table) {
    std::vector<KeyInfo> infos;
    for (const OptionKey<T>& k : table) infos.push_back(k.info);
    return KeySet(std::move(infos));
  }

  // The key at `path`, or nullptr.
  const KeyInfo* find(const std::string& path) const;
  // Whether `path` is a section ("radar", "radar.mount") of some key.
  bool is_section(const std::string& path) const { return sections_.count(path) > 0; }
  const std::vector<KeyInfo>& keys() const { return keys_; }
  const std::set<std::string>& sections() const { return sections_; }

 private:
  std::vector<KeyInfo> keys_;
  std::set<std::string> sections_;
};

}  // namespace omni
