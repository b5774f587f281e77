#pragma once
// The error of the YAML key engine: which file, which key path, what is wrong.

#include <stdexcept>
#include <string>

namespace omni {

// A bad value or file. what() reads "FILE: KEY: message" ("FILE: --set KEY: message" for an
// override, "FILE: message" when `key` is ""); callers may compose their own from the parts.
class KeyError : public std::runtime_error {
 public:
  KeyError(std::string file, std::string key, std::string message, bool from_override = false);

  const std::string& file() const noexcept { return file_; }
  // The full dotted key path ("objects[2].radius_m"); "" for file-level errors.
  const std::string& key() const noexcept { return key_; }
  const std::string& message() const noexcept { return message_; }
  // Whether the bad value (or the override itself) came from --set.
  bool from_override() const noexcept { return from_override_; }

 private:
  std::string file_, key_, message_;
  bool from_override_;
};

}  // namespace omni
