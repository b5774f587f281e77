#pragma once
// Who may call which route of the live HTTP API (issue 18 item 6), free of the HTTP library.
// Beyond loopback the routes that change the map or write files (RouteAccess::Mutating) require
// a token, given as `Authorization: Bearer TOKEN` or as the query parameter `token` (for
// EventSource, which cannot set headers); read-only routes too when http.read_requires_token.
// A cross-origin request (an Origin that is not the server's own) is refused unless
// http.cors_origin allows it, and then answered with the CORS headers.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "octo_server/live/http_options.hpp"

namespace omni {

// Every route is one or the other; the route table (octo_server/live/src/http_routes.cpp) says which.
// Public: the viewer page's shell, which holds no map data (its data routes are ReadOnly).
enum class RouteAccess { Public, ReadOnly, Mutating };

// What a request says about itself; empty views for absent headers.
struct AccessRequest {
  std::string_view method;
  std::string_view origin;         // Origin header
  std::string_view host;           // Host header
  std::string_view authorization;  // Authorization header
  std::string_view token_param;    // ?token=
};

// 0 = allowed; else the status (401, 403) and the reason. `headers` go on the reply either way.
struct AccessDecision {
  int status = 0;
  std::string reason;
  std::vector<std::pair<std::string, std::string>> headers;
};

class AccessPolicy {
 public:
  // The policy of a server bound to `bind_host`. A token is required when the host is not a
  // loopback address, or when options.token or options.read_requires_token is set; when required
  // and options.token is empty one is generated (generate_token()).
  AccessPolicy(const HttpOptions& options, const std::string& bind_host);

  bool token_required() const { return required_; }
  bool token_generated() const { return generated_; }
  // The token in force ("" when none is required).
  const std::string& token() const { return token_; }

  // The decision for a request to a route of `access`.
  AccessDecision check(const AccessRequest& request, RouteAccess access) const;
  // The answer to an OPTIONS (CORS preflight) request: 204 with the CORS headers for an allowed
  // origin, 403 otherwise. Never needs the token (browsers send none on preflights).
  AccessDecision preflight(const AccessRequest& request) const;

 private:
  // The CORS headers for an allowed cross-origin request, or a 403 decision.
  AccessDecision origin_decision(const AccessRequest& request) const;

  HttpOptions options_;
  bool required_ = false;
  bool generated_ = false;
  std::string token_;
};

// True for "localhost", 127.0.0.0/8 and ::1 (the only hosts that keep every route open).
bool is_loopback_host(const std::string& host);
// 32 bytes from the kernel's CSPRNG (getrandom), as 64 hex digits. Throws std::runtime_error when
// the kernel cannot provide them.
std::string generate_token();
// a == b in time that depends only on the lengths, not on where they differ.
bool tokens_equal(std::string_view a, std::string_view b);

}  // namespace omni
