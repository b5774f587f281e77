#pragma once
// The usb source as the live server consumes it: UsbEchoSource (the kit's RadarEcho messages)
// decoded by the raw chain (RangeProcessor) into pose-less sweeps, ready for PosedSource.

#include <memory>

#include "radar_io/core/sweep_feed.hpp"
#include "radar_io/signal/range_processor.hpp"
#include "radar_io/usb/source.hpp"

namespace omni {

// A raw decoder for EchoSweepFeed: each message's sweeps as range profiles (sensor 0), stamped
// message stamp + j t_sweep. Rejected messages return false with the decoder's reason.
EchoToSweeps range_profile_decoder(const RadarParams& radar, const RangeFftOptions& fft);

// Opens and configures the kit (throws like UsbEchoSource) and wraps it with
// range_profile_decoder. `log` receives the kit's events (configured, glitches, reconnects).
std::unique_ptr<SweepFeed> open_usb_sweep_feed(const UsbKitOptions& options, const RadarParams& radar,
                                               const RangeFftOptions& fft, UsbEventLog log = {});

}  // namespace omni
