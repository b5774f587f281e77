#include "octo_server/live/http_parse.hpp"

#include <charconv>
#include <cmath>

namespace omni {

double query_number(const QueryParams& params, const std::string& name) {
  if (params.count(name) != 1) throw HttpError(400, "query parameter '" + name + "' must be given once");
  const std::string& s = params.find(name)->second;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v))
    throw HttpError(400, "query parameter '" + name + "' = '" + s + "' is not a finite number");
  return v;
}

nlohmann::json body_object(const std::string& body, std::initializer_list<const char*> allowed) {
  if (body.find_first_not_of(" \t\r\n") == std::string::npos) return nlohmann::json::object();
  nlohmann::json j = nlohmann::json::parse(body, nullptr, false);
  if (j.is_discarded()) throw HttpError(400, "request body is not valid JSON");
  if (!j.is_object()) throw HttpError(400, "request body must be a JSON object");
  for (const auto& [key, value] : j.items()) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok) throw HttpError(400, "unknown key '" + key + "' in the request body");
  }
  return j;
}

Vec3 body_point(const nlohmann::json& body, const char* name) {
  if (!body.contains(name)) throw HttpError(400, std::string("'") + name + "' is missing: give [x, y, z] in metres");
  const nlohmann::json& v = body[name];
  if (!v.is_array() || v.size() != 3) throw HttpError(400, std::string("'") + name + "' must be [x, y, z]");
  Vec3 p;
  for (int i = 0; i < 3; ++i) {
    if (!v[static_cast<std::size_t>(i)].is_number())
      throw HttpError(400, std::string("'") + name + "' must hold numbers");
    p[i] = v[static_cast<std::size_t>(i)].get<double>();
  }
  if (!p.allFinite()) throw HttpError(400, std::string("'") + name + "' must be finite");
  return p;
}

}  // namespace omni
