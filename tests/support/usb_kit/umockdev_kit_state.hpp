#pragma once
// Internal to the umockdev kit emulator: the per-client URB queues of the usbdevfs handler.

#include <linux/usbdevice_fs.h>
#include <sys/ioctl.h>
#include <umockdev.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>

#include "support/usb_kit/umockdev_kit.hpp"

namespace omni::test {

using Clock = std::chrono::steady_clock;

// Resolves client memory at `offset` of `data` (umockdev_ioctl_data_resolve); throws
// std::runtime_error when umockdev cannot read it.
UMockdevIoctlData* resolve(UMockdevIoctlData* data, std::size_t offset, std::size_t len);

struct UmockdevKit::PendingUrb {
  UMockdevIoctlData* data = nullptr;  // the resolved usbdevfs_urb (buffer resolved as its child)
  std::uintptr_t client_address = 0;
  Clock::time_point submitted;
  usbdevfs_urb* urb() const { return reinterpret_cast<usbdevfs_urb*>(data->data); }
};

struct UmockdevKit::ClientState {
  std::deque<PendingUrb> pending_in, completed;
  ~ClientState() {
    for (auto* q : {&pending_in, &completed})
      for (PendingUrb& u : *q) g_object_unref(u.data);
  }
};

}  // namespace omni::test
