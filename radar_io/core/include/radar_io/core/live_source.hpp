#pragma once
// A source fed by a live link (tcp:, usb with a pose input): next() may block on the link, can be
// interrupted from another thread, and the link reports its counters while it runs.

#include <map>
#include <string>

#include "radar_io/core/source.hpp"

namespace omni {

// Counters of a live link, as octo_server's GET /status shows them.
struct LinkStatus {
  bool connected = false;
  long packets = 0;                      // packets / messages accepted from the link
  long rejected = 0;                     // corrupt or invalid packets / messages, skipped
  long disconnects = 0;                  // the link was lost while running
  long reconnects = 0;                   // ... and came back
  long sweeps_without_pose = 0;          // sweeps dropped because no pose matched them
  std::map<std::string, long> counters;  // further named counts (reject reasons, pose input, ...)
  std::string last_error;                // the latest problem, as a sentence ("" when none)
};

class LiveSource : public Source {
 public:
  // Makes a blocked or later next() return std::nullopt promptly. Thread-safe.
  virtual void interrupt() = 0;
  // A snapshot of the link's counters. Thread-safe.
  virtual LinkStatus link_status() const = 0;
};

}  // namespace omni
