#pragma once
// The live HTTP API's reading of a request (octo_server/live/http.hpp): query numbers and JSON
// bodies, free of the HTTP library and of the map, so that tests/fuzz/http drives exactly what the
// routes call. Every problem is an HttpError (400) whose what() is the reason sent back.

#include <initializer_list>
#include <map>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "radar_io/core/types.hpp"

namespace omni {

// A bad request; what() is the reason sent back as {"error": ...}.
class HttpError : public std::runtime_error {
 public:
  HttpError(int status, const std::string& reason) : std::runtime_error(reason), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

using QueryParams = std::multimap<std::string, std::string>;

// Query parameter `name` as a finite number (the whole value, std::from_chars syntax); HttpError
// 400 when it is missing, repeated or not a finite number.
double query_number(const QueryParams& params, const std::string& name);

// The body as a JSON object ({} when empty or white space), with only the `allowed` keys;
// HttpError 400 for invalid JSON, another JSON type or an unknown key.
nlohmann::json body_object(const std::string& body, std::initializer_list<const char*> allowed);

// Member `name` of a body object as a finite point [x, y, z] in metres; HttpError 400 otherwise.
Vec3 body_point(const nlohmann::json& body, const char* name);

}  // namespace omni
