#pragma once
// The viewer page (octo_server/viewer/web/, embedded in the binary at build time).

#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

namespace omni {

// The bytes of one embedded web file by name ("index.html", "viewer.css", "viewer.js"); throws
// std::out_of_range for another name. Defined in the generated viewer_assets.cpp.
std::string_view viewer_asset(const std::string& name);

// The whole page as one HTML document, its CSS and JavaScript inlined. With `embedded` null the
// page is the live viewer (it fetches from the server that serves it); otherwise it shows the map
// in `embedded` (octo_server/viewer/standalone.hpp) and needs no server.
std::string viewer_page(const nlohmann::json& embedded);

}  // namespace omni
