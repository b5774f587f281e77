#include "radar_io/usb/feed.hpp"

#include <utility>
#include <vector>

namespace omni {

EchoToSweeps range_profile_decoder(const RadarParams& radar, const RangeFftOptions& fft) {
  auto processor = std::make_shared<RangeProcessor>(radar, fft);
  auto profiles = std::make_shared<std::vector<SweepProfile>>();
  return [processor, profiles](const RadarEcho& echo, std::vector<StampedSweep>& sweeps, std::string& error) {
    profiles->clear();
    if (processor->process(echo, *profiles) == 0) {
      error = processor->decoder().last_rejection();
      return false;
    }
    for (SweepProfile& p : *profiles) sweeps.push_back(StampedSweep{p.stamp_s, 0, std::move(p.profile)});
    return true;
  };
}

std::unique_ptr<SweepFeed> open_usb_sweep_feed(const UsbKitOptions& options, const RadarParams& radar,
                                               const RangeFftOptions& fft, UsbEventLog log) {
  auto kit = std::make_unique<UsbEchoSource>(options, radar, std::move(log));
  return std::make_unique<EchoSweepFeed>(std::move(kit), range_profile_decoder(radar, fft));
}

}  // namespace omni
