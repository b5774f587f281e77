#pragma once
// The configuration loader: one YAML file plus `--set KEY=VALUE` overrides -> AppConfig.
// Keys are dotted paths of the YAML nesting (radar.mount.yaw_deg); the fixed names are in the
// docs/command-line.md#fixed-configuration-keys. Loading is strict: unknown keys, wrong types, out-of-range values
// and broken cross-key rules are errors naming the file and the key (exit status 2).

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "octo_server/config/app_config.hpp"
#include "radar_io/config/key_error.hpp"

namespace omni {

// A bad configuration. what() reads "FILE: KEY: message" ("FILE: --set KEY: message" for an
// override, "FILE: message" for file-level problems such as a syntax error with its line).
class ConfigError : public KeyError {
 public:
  // `key` "" for a file-level error; `from_override` for a value that came from --set.
  ConfigError(std::string file, std::string key, const std::string& message, bool from_override = false)
      : KeyError(std::move(file), std::move(key), message, from_override) {}
  // file(): the configuration file as given to load_config; key(): the dotted key path, "" for
  // file-level errors, the raw text of an override without "="; from_override(): whether the bad
  // value (or the override itself) came from --set.
};

// Reads `file`, applies `overrides` ("dotted.key=VALUE", VALUE a YAML scalar) in order on top,
// and fills an AppConfig; keys given nowhere keep the struct defaults. Relative `sim:` / `bag:`
// paths in the file's source.uri are resolved against the file's directory, those given by
// override against the current directory. Throws ConfigError on any problem.
AppConfig load_config(const std::filesystem::path& file, const std::vector<std::string>& overrides);

// The built-in defaults (the AppConfig struct's, as with an empty file) with `overrides` applied;
// errors name "(built-in defaults)" as the file. Relative paths in overrides are against the
// current directory.
AppConfig load_default_config(const std::vector<std::string>& overrides);

// Every accepted key, one per line ("  KEY  TYPE, default D: meaning"), then the rules between
// keys; no heading line (the caller adds one, e.g. in `octo_server --help`).
std::string config_keys_help();

}  // namespace omni
