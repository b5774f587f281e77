#include "octo_server/source_factory.hpp"

#include "radar_io/scene.hpp"
#include "radar_io/sim_source.hpp"

namespace omni {
namespace {

constexpr const char* kSupported = "supported: sim:SCENE.yaml";

}  // namespace

std::unique_ptr<Source> open_source(const std::string& uri, const AppConfig& config) {
  const auto colon = uri.find(':');
  const std::string scheme = uri.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : uri.substr(colon + 1);
  if (scheme == "sim") {
    if (rest.empty()) throw SourceError("source '" + uri + "': sim: needs a scene file (sim:SCENE.yaml)");
    if (config.sim.level != SimLevel::Profile)
      throw SourceError("sim.level: 'raw' needs the raw signal chain, which this build does not have");
    try {
      return std::make_unique<SimSource>(load_scene(rest), config.radar, config.mount, config.sim);
    } catch (const SceneError& e) {
      throw SourceError(e.what());
    }
  }
  if (scheme == "bag" || scheme == "usb" || scheme == "tcp")
    throw SourceError("source '" + uri + "': the " + scheme + " source is not in this build (" + kSupported + ")");
  throw SourceError("source '" + uri + "': unknown scheme '" + scheme + "' (" + kSupported + ")");
}

}  // namespace omni
