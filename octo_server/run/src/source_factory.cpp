#include "octo_server/run/source_factory.hpp"

#include <stdexcept>

#include "radar_io/bag/source.hpp"
#include "radar_io/link/posed_source.hpp"
#include "radar_io/link/tcp_source.hpp"
#include "radar_io/usb/feed.hpp"
#include "radar_io/usb/vco.hpp"
#include "sim/scene.hpp"
#include "sim/source.hpp"

namespace omni {
namespace {

constexpr const char* kSupported = "supported: sim:SCENE.yaml, bag:FILE.bag, usb[:SERIAL], tcp:HOST:PORT";

}  // namespace

std::unique_ptr<Source> open_source(const std::string& uri, const AppConfig& config, const SourceLog& log,
                                    const PoseProviderFactory& ros_poses) {
  const auto colon = uri.find(':');
  const std::string scheme = uri.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : uri.substr(colon + 1);
  if (scheme == "sim") {
    if (rest.empty()) throw SourceError("source '" + uri + "': sim: needs a scene file (sim:SCENE.yaml)");
    try {
      return std::make_unique<SimSource>(load_scene(rest), config.radar, configured_mounts(config), config.sim,
                                         config.range_fft);
    } catch (const SceneError& e) {
      throw SourceError(e.what());
    } catch (const std::invalid_argument& e) {  // simulator options that do not fit together
      throw SourceError(e.what());
    }
  }
  if (!config.poses_uri.empty() && scheme != "usb")
    throw SourceError("source.poses / --poses: only pose-less sources (usb) take a pose input; '" + scheme +
                      ":' sources bring their own poses");
  if (scheme == "tcp") {
    TcpSourceOptions options;
    options.pose_match = config.live.pose_match;
    options.idle_timeout_s = config.live.link_timeout_s;
    try {
      // Raw echo packets go through the same raw chain as bags and the kit.
      return std::make_unique<TcpSource>(net::parse_endpoint(rest), options,
                                         range_profile_decoder(config.radar, config.range_fft));
    } catch (const std::invalid_argument& e) {
      throw SourceError("source '" + uri + "': " + e.what());
    }
  }
  if (scheme == "bag") {
    if (rest.empty()) throw SourceError("source '" + uri + "': bag: needs a bag file (bag:FILE.bag)");
    try {
      return std::make_unique<BagSource>(rest, config.bag, config.radar, config.range_fft, config.mount);
    } catch (const BagError& e) {
      throw SourceError(e.what());
    }
  }
  if (scheme == "usb") {
    if (config.poses_uri.empty())
      throw SourceError("source '" + uri +
                        "': the kit measures no motion: give its poses with --poses tcp:HOST:PORT "
                        "or udp:HOST:PORT (source.poses)");
    UsbKitOptions usb = config.usb;
    usb.serial = rest;
    if (config.poses_uri == "ros" && !ros_poses)
      throw SourceError("source.poses / --poses ros: this program takes no poses from ROS (octo_server does)");
    try {
      if (config.poses_uri == "ros")
        return std::make_unique<PosedSource>(open_usb_sweep_feed(usb, config.radar, config.range_fft, log), ros_poses,
                                             config.live.pose_match);
      return std::make_unique<PosedSource>(open_usb_sweep_feed(usb, config.radar, config.range_fft, log),
                                           config.poses_uri, config.live.pose_match);
    } catch (const usb::UsbError& e) {
      throw SourceError(e.what());
    } catch (const usb::VcoTableError& e) {
      throw SourceError(std::string("radar.usb.vco_table_file: ") + e.what());
    } catch (const std::invalid_argument& e) {
      throw SourceError("source '" + uri + "': " + e.what());
    }
  }
  throw SourceError("source '" + uri + "': unknown scheme '" + scheme + "' (" + kSupported + ")");
}

}  // namespace omni
