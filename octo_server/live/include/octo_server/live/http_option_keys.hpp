#pragma once
// The configuration keys of HttpOptions (section `http`): path, member, kind, range and help,
// written once; read by the YAML engine (radar_io/config), shown by `octo_server --help`.
// Header-only, as octo_server/live/option_keys.hpp.

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "octo_server/live/http_options.hpp"
#include "radar_io/core/option_key_builders.hpp"
#include "radar_io/core/option_keys.hpp"
#include "radar_io/core/option_rules.hpp"

namespace omni {

// Every key of HttpOptions, paths relative to `http.`, in help order.
inline const OptionKeys<HttpOptions>& http_option_keys();
// The rules between its keys (none).
inline const OptionRules<HttpOptions>& http_option_rules();
// Throws std::invalid_argument naming the key path ("http.KEY: must be ...") unless every key is
// in its range.
inline void validate(const HttpOptions& options);

namespace http_keys {

inline constexpr std::size_t kMinTokenChars = 16;

// Why `token` cannot be a token (too short, or characters a header or a query cannot carry).
inline std::optional<std::string> token_violation(const std::string& token) {
  if (token.empty()) return std::nullopt;
  if (token.size() < kMinTokenChars)
    return "must be at least " + std::to_string(kMinTokenChars) + " characters (or empty: generated)";
  for (const char c : token) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
                    c == '_' || c == '.' || c == '~';
    if (!ok) return "may hold only letters, digits and - _ . ~";
  }
  return std::nullopt;
}

// Why `origin` is not "", "*" or SCHEME://HOST[:PORT] (no path).
inline std::optional<std::string> origin_violation(const std::string& origin) {
  if (origin.empty() || origin == "*") return std::nullopt;
  const std::size_t scheme_end = origin.find("://");
  const bool scheme_ok = origin.rfind("http://", 0) == 0 || origin.rfind("https://", 0) == 0;
  if (!scheme_ok || scheme_end == std::string::npos || origin.size() == scheme_end + 3 ||
      origin.find('/', scheme_end + 3) != std::string::npos)
    return "must be \"\", \"*\" or an origin like \"http://laptop:8080\" (scheme, host, port; no path)";
  return std::nullopt;
}

}  // namespace http_keys

inline const OptionKeys<HttpOptions>& http_option_keys() {
  static const OptionKeys<HttpOptions> table = [] {
    OptionKeys<HttpOptions> t;
    // The token is never shown (help, reports): only whether one is set.
    OptionKey<HttpOptions> token = keys::custom<HttpOptions>(
        "token", "string",
        [](HttpOptions& o, const std::string& text, const std::filesystem::path&) {
          if (const auto why = http_keys::token_violation(text)) throw std::invalid_argument(*why);
          o.token = text;
        },
        [](const HttpOptions& o) { return std::string(o.token.empty() ? "\"\"" : "(set)"); },
        "http: the token the routes that change the map or write files require beyond loopback (Authorization: "
        "Bearer TOKEN or ?token=); \"\" = generated at start and printed once");
    token.check = [](const HttpOptions& o) { return http_keys::token_violation(o.token); };
    t.push_back(std::move(token));
    t.push_back(keys::flag<HttpOptions>("read_requires_token", OMNI_KEY_FIELD(read_requires_token),
                                        "http: the read-only routes require the token too"));
    OptionKey<HttpOptions> cors = keys::custom<HttpOptions>(
        "cors_origin", "string",
        [](HttpOptions& o, const std::string& text, const std::filesystem::path&) {
          if (const auto why = http_keys::origin_violation(text)) throw std::invalid_argument(*why);
          o.cors_origin = text;
        },
        [](const HttpOptions& o) { return "\"" + o.cors_origin + "\""; },
        "http: the Origin allowed cross-origin (\"http://HOST:PORT\" or \"*\"); others get 403; \"\" = none");
    cors.check = [](const HttpOptions& o) { return http_keys::origin_violation(o.cors_origin); };
    t.push_back(std::move(cors));
    t.push_back(keys::number<HttpOptions>(
        "read_timeout_s", OMNI_KEY_FIELD(read_timeout_s), key_range::closed(0.1, 3600),
        "http: a request's line, headers and body must arrive within this, or the connection is closed (s)"));
    t.push_back(keys::integer<HttpOptions>("max_connections", OMNI_KEY_FIELD(max_connections), 1, 4096,
                                           "http: connections served at once; more are answered 503"));
    return t;
  }();
  return table;
}

inline const OptionRules<HttpOptions>& http_option_rules() {
  static const OptionRules<HttpOptions> rules = {};
  return rules;
}

inline void validate(const HttpOptions& options) {
  keys::check_options(options, http_option_keys(), http_option_rules(), "http.");
}

}  // namespace omni
