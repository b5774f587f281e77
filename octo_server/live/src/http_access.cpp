#include "octo_server/live/http_access.hpp"

#include <arpa/inet.h>
#include <sys/random.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace omni {
namespace {

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

// The token of "Bearer TOKEN" (scheme case-insensitive), or "" for another scheme.
std::string_view bearer_token(std::string_view authorization) {
  constexpr std::string_view kScheme = "bearer ";
  if (authorization.size() <= kScheme.size() || !iequals(authorization.substr(0, kScheme.size()), kScheme)) return {};
  std::string_view token = authorization.substr(kScheme.size());
  while (!token.empty() && token.front() == ' ') token.remove_prefix(1);
  while (!token.empty() && token.back() == ' ') token.remove_suffix(1);
  return token;
}

// An Origin that names this server (same-origin requests from its own pages carry one too).
bool same_origin(std::string_view origin, std::string_view host) {
  if (host.empty()) return false;
  for (std::string_view scheme : {"http://", "https://"})
    if (origin.size() == scheme.size() + host.size() && iequals(origin.substr(0, scheme.size()), scheme) &&
        iequals(origin.substr(scheme.size()), host))
      return true;
  return false;
}

}  // namespace

AccessPolicy::AccessPolicy(const HttpOptions& options, const std::string& bind_host) : options_(options) {
  required_ = !is_loopback_host(bind_host) || !options.token.empty() || options.read_requires_token;
  if (!required_) return;
  token_ = options.token;
  if (token_.empty()) {
    token_ = generate_token();
    generated_ = true;
  }
}

AccessDecision AccessPolicy::origin_decision(const AccessRequest& r) const {
  AccessDecision d;
  if (r.origin.empty() || same_origin(r.origin, r.host)) return d;
  if (options_.cors_origin == "*" || (!options_.cors_origin.empty() && iequals(r.origin, options_.cors_origin))) {
    d.headers.emplace_back("Access-Control-Allow-Origin", std::string(r.origin));
    d.headers.emplace_back("Vary", "Origin");
    return d;
  }
  d.status = 403;
  d.reason = "cross-origin request from " + std::string(r.origin) + " refused (allow it with http.cors_origin)";
  return d;
}

AccessDecision AccessPolicy::check(const AccessRequest& r, RouteAccess access) const {
  AccessDecision d = origin_decision(r);
  if (d.status != 0) return d;
  const bool needs_token = required_ && (access == RouteAccess::Mutating ||
                                         (access == RouteAccess::ReadOnly && options_.read_requires_token));
  if (!needs_token) return d;
  const std::string_view given = !r.authorization.empty() ? bearer_token(r.authorization) : r.token_param;
  if (!given.empty() && tokens_equal(given, token_)) return d;
  d.status = 401;
  d.reason = given.empty() ? std::string(r.method) + " needs the token: Authorization: Bearer TOKEN (or ?token=)"
                           : "wrong token";
  d.headers.emplace_back("WWW-Authenticate", "Bearer");
  return d;
}

AccessDecision AccessPolicy::preflight(const AccessRequest& r) const {
  AccessDecision d = origin_decision(r);
  if (d.status != 0) return d;
  d.status = 204;
  d.headers.emplace_back("Access-Control-Allow-Methods", "GET, POST, OPTIONS");
  d.headers.emplace_back("Access-Control-Allow-Headers", "Authorization, Content-Type");
  d.headers.emplace_back("Access-Control-Max-Age", "600");
  return d;
}

bool is_loopback_host(const std::string& host) {
  if (iequals(host, "localhost")) return true;
  in_addr v4{};
  if (inet_pton(AF_INET, host.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, host.c_str(), &v6) == 1) return IN6_IS_ADDR_LOOPBACK(&v6);
  return false;
}

std::string generate_token() {
  unsigned char bytes[32];
  std::size_t got = 0;
  while (got < sizeof bytes) {
    const ssize_t n = getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw std::runtime_error(std::string("cannot generate the HTTP token: getrandom: ") + std::strerror(errno));
    got += static_cast<std::size_t>(n);
  }
  static const char kHex[] = "0123456789abcdef";
  std::string token;
  for (const unsigned char b : bytes) {
    token += kHex[b >> 4];
    token += kHex[b & 0xF];
  }
  return token;
}

bool tokens_equal(std::string_view a, std::string_view b) {
  // Every byte of the longer one is visited; the result depends on all of them at once.
  const std::size_t n = a.size() > b.size() ? a.size() : b.size();
  unsigned diff = a.size() == b.size() ? 0u : 1u;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= static_cast<unsigned>(x ^ y);
  }
  volatile unsigned result = diff;
  return result == 0;
}

}  // namespace omni
