#pragma once
// Opens a frame source from its URI (contract section 8).

#include <memory>
#include <stdexcept>
#include <string>

#include "octo_server/app_config.hpp"
#include "radar_io/source.hpp"

namespace omni {

// Bad source URI or unreadable/invalid source description: exit status 2.
class SourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `sim:SCENE.yaml` runs the built-in simulator. Other schemes of the contract (bag:, usb, tcp:)
// and unknown schemes throw SourceError naming the URI and the schemes this build supports.
std::unique_ptr<Source> open_source(const std::string& uri, const AppConfig& config);

}  // namespace omni
