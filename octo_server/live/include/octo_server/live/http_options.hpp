#pragma once
// Options of the live server's HTTP API (configuration section `http`): who may call which route
// (octo_server/live/http_access.hpp) and how long and how many clients are served
// (octo_server/live/http_server.hpp).

#include <string>

namespace omni {

struct HttpOptions {
  // The token the routes that change the map or write files require (Authorization: Bearer
  // TOKEN, or ?token=TOKEN). "" = generated at start when the server binds beyond loopback (and
  // printed once); on loopback "" keeps every route open.
  std::string token;
  bool read_requires_token = false;  // the read-only routes require the token as well
  std::string cors_origin;           // Origin allowed cross-origin ("http://laptop:8080" or "*"); "" = none
  double read_timeout_s = 10.0;      // a request's line, headers and body must arrive within this (s)
  int max_connections = 64;          // connections served at once; more are answered 503
};

}  // namespace omni
