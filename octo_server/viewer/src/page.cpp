#include "octo_server/viewer/page.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace omni {
namespace {

// `text` with every `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// Puts `content` in place of the first `marker` of the page at or after `from` and returns where the
// content ends (markers are filled in page order, never searched for inside content put in before);
// std::logic_error when the marker is not there.
std::size_t fill(std::string& page, std::size_t from, const std::string& marker, const std::string& content) {
  const std::size_t at = page.find(marker, from);
  if (at == std::string::npos) throw std::logic_error("viewer page has no " + marker);
  page.replace(at, marker.size(), content);
  return at + content.size();
}

}  // namespace

std::string viewer_page(const nlohmann::json& embedded) {
  std::string page(viewer_asset("index.html"));
  // Inside <script> and <style> nothing may close the element early: "</" never ends a JSON string
  // (every '<' is escaped) and in the bundled script it only occurs in strings, templates and
  // regular expressions, where "<\/" means the same.
  const std::string data = replaced(embedded.is_null() ? "null" : embedded.dump(), "<", "\\u003c");
  const std::string script = replaced(std::string(viewer_asset("viewer.js")), "</", "<\\/");
  std::size_t at = fill(page, 0, "/*OMNI_CSS*/", replaced(std::string(viewer_asset("viewer.css")), "</", "<\\/"));
  at = fill(page, at, "/*OMNI_DATA*/", "window.OMNI_EMBEDDED = " + data + ";");
  fill(page, at, "/*OMNI_JS*/", script);
  return page;
}

}  // namespace omni
