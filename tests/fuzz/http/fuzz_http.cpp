// The live HTTP API's request reading (octo_server/live/http_parse.hpp), as the routes call it:
// /occupancy's query numbers, /save's and /clear_bbox's JSON bodies. Input: "k=v&k=v..." query
// text, a newline, then the body. A result or an HttpError 400, nothing else.
#include <cstddef>
#include <cstdint>
#include <string>

#include "../fuzz_support.hpp"
#include "octo_server/live/http_parse.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = omni::fuzz::as_text(data, size);
  const std::size_t nl = text.find('\n');
  std::string_view query = text.substr(0, nl);
  const std::string body(nl == std::string_view::npos ? std::string_view() : text.substr(nl + 1));
  omni::QueryParams params;
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    const std::size_t eq = pair.find('=');
    params.emplace(std::string(pair.substr(0, eq)),
                   eq == std::string_view::npos ? std::string() : std::string(pair.substr(eq + 1)));
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  auto expect_400 = [](const omni::HttpError& e) {
    if (e.status() != 400) __builtin_trap();
  };
  try {
    for (const char* axis : {"x", "y", "z"}) (void)omni::query_number(params, axis);
  } catch (const omni::HttpError& e) {
    expect_400(e);
  }
  try {
    const nlohmann::json j = omni::body_object(body, {"prefix"});
    if (j.contains("prefix") && j["prefix"].is_string()) (void)j["prefix"].get<std::string>();
  } catch (const omni::HttpError& e) {
    expect_400(e);
  }
  try {
    const nlohmann::json j = omni::body_object(body, {"min", "max"});
    (void)omni::body_point(j, "min");
    (void)omni::body_point(j, "max");
  } catch (const omni::HttpError& e) {
    expect_400(e);
  }
  return 0;
}
