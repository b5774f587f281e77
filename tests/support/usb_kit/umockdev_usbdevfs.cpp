// The usbdevfs side of UmockdevKit: what the Linux kernel would answer libusb on the kit's
// device node, with the transfers themselves handed to the KitModel.

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "support/usb_kit/umockdev_kit.hpp"
#include "support/usb_kit/umockdev_kit_state.hpp"

namespace omni::test {
namespace {

constexpr auto kLatency = std::chrono::milliseconds(2);  // the FT232H latency timer the host sets
// What a current kernel on an xHCI controller reports: libusb then sends one URB per transfer.
constexpr std::uint32_t kCaps = USBDEVFS_CAP_ZERO_PACKET | USBDEVFS_CAP_BULK_CONTINUATION |
                                USBDEVFS_CAP_NO_PACKET_SIZE_LIM | USBDEVFS_CAP_BULK_SCATTER_GATHER |
                                USBDEVFS_CAP_REAP_AFTER_DISCONNECT;
constexpr int kUsbSpeedHigh = 3;

// A USB string descriptor (UTF-16LE) of ASCII text.
std::vector<std::uint8_t> string_descriptor(const std::vector<std::uint8_t>& text) {
  std::vector<std::uint8_t> d = {static_cast<std::uint8_t>(2 + 2 * text.size()), 3};
  for (const std::uint8_t c : text) d.insert(d.end(), {c, 0});
  return d;
}

struct Result {
  long value = 0;
  int error = 0;
};
constexpr Result fail(int error) {
  return {-1, error};
}

}  // namespace

UMockdevIoctlData* resolve(UMockdevIoctlData* data, std::size_t offset, std::size_t len) {
  GError* error = nullptr;
  UMockdevIoctlData* child = umockdev_ioctl_data_resolve(data, offset, len, &error);
  if (error) {
    std::string what = error->message;
    g_error_free(error);
    throw std::runtime_error("umockdev: cannot resolve client memory: " + what);
  }
  return child;
}

int UmockdevKit::handle(UMockdevIoctlClient* client) {
  const unsigned long request = umockdev_ioctl_client_get_request(client);
  UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
  Result r;
  try {
    std::lock_guard lock(mutex_);
    ClientState*& state = clients_[client];
    if (!state) state = new ClientState;
    const bool reap = request == USBDEVFS_REAPURB || request == USBDEVFS_REAPURBNDELAY;
    if (disconnected_ && !reap) {
      r = fail(ENODEV);
    } else if (request == USBDEVFS_GET_CAPABILITIES) {
      std::memcpy(resolve(arg, 0, sizeof kCaps)->data, &kCaps, sizeof kCaps);
    } else if (request == USBDEVFS_GET_SPEED) {
      r.value = kUsbSpeedHigh;
    } else if (request == USBDEVFS_GETDRIVER) {
      auto* g = reinterpret_cast<usbdevfs_getdriver*>(resolve(arg, 0, sizeof(usbdevfs_getdriver))->data);
      if (g->interface == 0 && driver_bound_)
        std::strcpy(g->driver, "ftdi_sio");
      else
        r = fail(ENODATA);
    } else if (request == USBDEVFS_IOCTL) {
      auto* io = reinterpret_cast<usbdevfs_ioctl*>(resolve(arg, 0, sizeof(usbdevfs_ioctl))->data);
      if (io->ifno != 0)
        r = fail(EINVAL);
      else if (io->ioctl_code == static_cast<int>(USBDEVFS_DISCONNECT))
        r = driver_bound_ ? (driver_bound_ = false, Result{}) : fail(ENODATA);
      else if (io->ioctl_code == static_cast<int>(USBDEVFS_CONNECT))
        driver_bound_ = true;
      else
        r = fail(ENOTTY);
    } else if (request == USBDEVFS_CLAIMINTERFACE) {
      const auto ifno = *reinterpret_cast<unsigned*>(resolve(arg, 0, sizeof(unsigned))->data);
      if (ifno != 0)
        r = fail(ENOENT);
      else if (claimed_elsewhere_ || driver_bound_)
        r = fail(EBUSY);
      else
        claimed_ = true;
    } else if (request == USBDEVFS_RELEASEINTERFACE) {
      claimed_ = false;
    } else if (request == USBDEVFS_SETCONFIGURATION || request == USBDEVFS_CLEAR_HALT || request == USBDEVFS_RESETEP) {
      // accepted: nothing to emulate
    } else if (request == USBDEVFS_SUBMITURB) {
      submit(client, *state);
    } else if (request == USBDEVFS_DISCARDURB) {
      const auto address = *reinterpret_cast<std::uintptr_t*>(arg->data);
      r = fail(EINVAL);  // already completed, unless still pending
      for (auto it = state->pending_in.begin(); it != state->pending_in.end(); ++it) {
        if (it->client_address != address) continue;
        it->urb()->status = -ENOENT;
        it->urb()->actual_length = 0;
        state->completed.push_back(*it);
        state->pending_in.erase(it);
        r = {};
        break;
      }
    } else if (reap) {
      pump(*state);
      if (state->completed.empty()) {
        r = fail(disconnected_ ? ENODEV : EAGAIN);
      } else {
        PendingUrb done = state->completed.front();
        state->completed.pop_front();
        umockdev_ioctl_data_set_ptr(resolve(arg, 0, sizeof(void*)), 0, done.data);
        g_object_unref(done.data);
      }
    } else {
      unknown_.push_back(request);
      r = fail(ENOTTY);
    }
  } catch (const std::exception&) {
    r = fail(EIO);
  }
  umockdev_ioctl_client_complete(client, r.value, r.error);
  return TRUE;
}

void UmockdevKit::submit(UMockdevIoctlClient* client, ClientState& state) {
  UMockdevIoctlData* data = resolve(umockdev_ioctl_client_get_arg(client), 0, sizeof(usbdevfs_urb));
  auto* urb = reinterpret_cast<usbdevfs_urb*>(data->data);
  if (urb->buffer_length > 0)
    resolve(data, offsetof(usbdevfs_urb, buffer), static_cast<std::size_t>(urb->buffer_length));
  PendingUrb pending{static_cast<UMockdevIoctlData*>(g_object_ref(data)), data->client_addr, Clock::now()};
  urb->status = 0;
  if (urb->type == USBDEVFS_URB_TYPE_CONTROL) {
    control_urb(urb);
    state.completed.push_back(pending);
  } else if (urb->type == USBDEVFS_URB_TYPE_BULK && urb->endpoint == usb::kEndpointOut) {
    model_.bulk_out(static_cast<const std::uint8_t*>(urb->buffer), static_cast<std::size_t>(urb->buffer_length));
    urb->actual_length = urb->buffer_length;
    state.completed.push_back(pending);
  } else if (urb->type == USBDEVFS_URB_TYPE_BULK && urb->endpoint == usb::kEndpointIn) {
    urb->actual_length = 0;
    state.pending_in.push_back(pending);
  } else {
    urb->status = -EPIPE;  // no such endpoint: stall
    urb->actual_length = 0;
    state.completed.push_back(pending);
  }
}

void UmockdevKit::control_urb(void* urb_struct) {
  auto* urb = static_cast<usbdevfs_urb*>(urb_struct);
  auto* setup = static_cast<std::uint8_t*>(urb->buffer);
  const std::uint8_t type = setup[0], request = setup[1];
  const auto value = static_cast<std::uint16_t>(setup[2] | setup[3] << 8);
  const auto index = static_cast<std::uint16_t>(setup[4] | setup[5] << 8);
  const std::size_t length = static_cast<std::size_t>(setup[6] | setup[7] << 8);
  urb->actual_length = 0;
  if (type == 0x80 && request == 6 && (value >> 8) == 3) {  // GET_DESCRIPTOR (string)
    const auto which = static_cast<std::uint8_t>(value & 0xFF);
    std::vector<std::uint8_t> d = which == 0   ? std::vector<std::uint8_t>{4, 3, 0x09, 0x04}
                                  : which == 1 ? string_descriptor(manufacturer_)
                                  : which == 2 ? string_descriptor(product_)
                                  : which == 3 ? string_descriptor(serial_)
                                               : std::vector<std::uint8_t>{};
    if (d.empty()) {
      urb->status = -EPIPE;
      return;
    }
    const std::size_t n = std::min({d.size(), length, static_cast<std::size_t>(urb->buffer_length) - 8});
    std::memcpy(setup + 8, d.data(), n);
    urb->actual_length = static_cast<int>(n);
    return;
  }
  model_.control(type, request, value, index);
  if (type & 0x80) urb->status = -EPIPE;  // no other IN request is emulated: stall
}

void UmockdevKit::pump(ClientState& state) {
  while (!state.pending_in.empty()) {
    PendingUrb& u = state.pending_in.front();
    usbdevfs_urb* urb = u.urb();
    if (disconnected_) {
      urb->status = -ESHUTDOWN;
      urb->actual_length = 0;
    } else {
      const auto bytes =
          model_.bulk_in(static_cast<std::size_t>(urb->buffer_length), Clock::now() - u.submitted >= kLatency);
      if (!bytes) return;
      std::memcpy(urb->buffer, bytes->data(), bytes->size());
      urb->actual_length = static_cast<int>(bytes->size());
    }
    state.completed.push_back(u);
    state.pending_in.pop_front();
  }
}

}  // namespace omni::test
