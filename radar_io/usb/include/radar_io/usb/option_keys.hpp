#pragma once
// The configuration keys of UsbKitOptions (section `radar.usb`): each key's path, member, kind, range
// and help, written once; the YAML engine (radar_io/config) reads them, `octo_server --help`
// shows them.

#include "radar_io/core/option_keys.hpp"
#include "radar_io/usb/options.hpp"

namespace omni {

// Every key of UsbKitOptions, paths relative to `radar.usb.`, in help order.
const OptionKeys<UsbKitOptions>& usb_kit_option_keys();
// The rules between its keys.
const OptionRules<UsbKitOptions>& usb_kit_option_rules();
// Throws std::invalid_argument naming the key path ("radar.usb.KEY: must be ...") unless every
// key is in its range and every rule holds.
void validate(const UsbKitOptions& options);

}  // namespace omni
