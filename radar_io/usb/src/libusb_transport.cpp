// The libusb-1.0 side of UsbTransport: find, open, detach ftdi_sio, claim; then plain control
// and bulk transfers. Everything the kit's protocol means lives in radar_io/usb/src/kit.cpp.

#include <libusb.h>

#include <string>
#include <vector>

#include "radar_io/usb/protocol.hpp"
#include "radar_io/usb/transport.hpp"

namespace omni::usb {
namespace {

UsbFailure failure_of(int code) {
  switch (code) {
    case LIBUSB_ERROR_NO_DEVICE:
      return UsbFailure::Disconnected;
    case LIBUSB_ERROR_ACCESS:
      return UsbFailure::NoPermission;
    case LIBUSB_ERROR_BUSY:
      return UsbFailure::Busy;
    case LIBUSB_ERROR_TIMEOUT:
      return UsbFailure::Timeout;
    case LIBUSB_ERROR_NOT_FOUND:
      return UsbFailure::NotFound;
    default:
      return UsbFailure::Io;
  }
}

[[noreturn]] void fail(int code, const std::string& what) {
  throw UsbError(failure_of(code), "usb: " + what + ": " + libusb_error_name(code));
}

std::string where(libusb_device* dev) {
  return "bus " + std::to_string(libusb_get_bus_number(dev)) + " address " +
         std::to_string(libusb_get_device_address(dev));
}

std::string string_descriptor(libusb_device_handle* h, std::uint8_t index) {
  if (index == 0) return "";
  unsigned char buf[256];
  const int n = libusb_get_string_descriptor_ascii(h, index, buf, sizeof buf);
  return n > 0 ? std::string(reinterpret_cast<const char*>(buf), static_cast<std::size_t>(n)) : "";
}

class LibusbTransport : public UsbTransport {
 public:
  LibusbTransport(libusb_context* ctx, libusb_device_handle* h, std::string where, std::string serial, int timeout_ms)
      : ctx_(ctx), h_(h), where_(std::move(where)), serial_(std::move(serial)), timeout_ms_(timeout_ms) {}
  ~LibusbTransport() override {
    libusb_release_interface(h_, kInterface);
    libusb_close(h_);
    libusb_exit(ctx_);
  }
  LibusbTransport(const LibusbTransport&) = delete;
  LibusbTransport& operator=(const LibusbTransport&) = delete;

  void control_out(std::uint8_t request, std::uint16_t value, std::uint16_t index) override {
    const int r = libusb_control_transfer(h_, kFtdiRequestType, request, value, index, nullptr, 0,
                                          static_cast<unsigned>(timeout_ms_));
    if (r < 0) fail(r, "control request " + std::to_string(request) + " to " + where_);
  }

  void bulk_write(std::span<const std::uint8_t> bytes) override {
    std::vector<std::uint8_t> copy(bytes.begin(), bytes.end());  // libusb takes a non-const buffer
    std::size_t done = 0;
    while (done < copy.size()) {
      int n = 0;
      const int r = libusb_bulk_transfer(h_, kEndpointOut, copy.data() + done, static_cast<int>(copy.size() - done), &n,
                                         static_cast<unsigned>(timeout_ms_));
      done += static_cast<std::size_t>(n);
      if (r < 0) fail(r, "bulk write to " + where_);
    }
  }

  std::size_t bulk_read(std::span<std::uint8_t> buffer, int timeout_ms) override {
    int n = 0;
    const int r = libusb_bulk_transfer(h_, kEndpointIn, buffer.data(), static_cast<int>(buffer.size()), &n,
                                       static_cast<unsigned>(timeout_ms));
    if (r < 0 && r != LIBUSB_ERROR_TIMEOUT) fail(r, "bulk read from " + where_);
    return static_cast<std::size_t>(n);
  }

  std::string describe() const override { return where_ + " serial " + serial_; }
  std::string serial() const override { return serial_; }

 private:
  libusb_context* ctx_;
  libusb_device_handle* h_;
  std::string where_, serial_;
  int timeout_ms_;
};

// Owns a device list for the duration of a search.
struct DeviceList {
  libusb_device** devices = nullptr;
  ssize_t count = 0;
  ~DeviceList() {
    if (devices) libusb_free_device_list(devices, 1);
  }
};

// Opens `dev` when it is the kit wanted; otherwise notes why not in `seen` and returns nullptr.
libusb_device_handle* try_kit(libusb_device* dev, const std::string& serial, std::string& seen, std::string& denied,
                              std::string& found_serial) {
  libusb_device_descriptor d{};
  if (libusb_get_device_descriptor(dev, &d) != 0 || d.idVendor != kVendorId || d.idProduct != kProductId)
    return nullptr;
  libusb_device_handle* h = nullptr;
  if (const int r = libusb_open(dev, &h); r != 0) {
    if (r == LIBUSB_ERROR_ACCESS)
      denied += (denied.empty() ? "" : ", ") + where(dev);
    else
      seen += "; 0403:6014 at " + where(dev) + " cannot be opened (" + libusb_error_name(r) + ")";
    return nullptr;
  }
  const std::string product = string_descriptor(h, d.iProduct);
  found_serial = string_descriptor(h, d.iSerialNumber);
  if (product == kProductName && (serial.empty() || serial == found_serial)) return h;
  seen += "; 0403:6014 '" + product + "' serial '" + found_serial + "' at " + where(dev);
  libusb_close(h);
  return nullptr;
}

// Detaches ftdi_sio (what the thesis's udev rule did) and claims interface 0.
void claim(libusb_device_handle* h, const std::string& at) {
  if (libusb_kernel_driver_active(h, kInterface) == 1) {
    if (const int r = libusb_detach_kernel_driver(h, kInterface); r != 0 && r != LIBUSB_ERROR_NOT_FOUND) {
      if (r == LIBUSB_ERROR_ACCESS)
        throw UsbError(UsbFailure::NoPermission, "usb: cannot detach ftdi_sio from the kit at " + at +
                                                     ": permission denied.\n" + udev_rule_help());
      fail(r, "cannot detach the kernel driver ftdi_sio from the kit at " + at);
    }
  }
  if (const int r = libusb_claim_interface(h, kInterface); r != 0) {
    if (r == LIBUSB_ERROR_BUSY)
      throw UsbError(UsbFailure::Busy, "usb: the kit at " + at +
                                           " is busy: another program holds its interface 0 "
                                           "(another octo_server, the vendor's tool?); close it and retry");
    if (r == LIBUSB_ERROR_ACCESS)
      throw UsbError(UsbFailure::NoPermission,
                     "usb: cannot claim the kit at " + at + ": permission denied.\n" + udev_rule_help());
    fail(r, "cannot claim interface 0 of the kit at " + at);
  }
}

}  // namespace

std::unique_ptr<UsbTransport> open_kit_libusb(const std::string& serial, int timeout_ms) {
  libusb_context* ctx = nullptr;
  if (const int r = libusb_init(&ctx); r != 0) fail(r, "libusb cannot start");
  const std::string wanted = std::string(kProductName) + (serial.empty() ? "" : " with serial " + serial);
  libusb_device_handle* h = nullptr;
  std::string seen, denied, found_serial, at;
  {
    DeviceList list;
    list.count = libusb_get_device_list(ctx, &list.devices);
    if (list.count < 0) {
      libusb_exit(ctx);
      fail(static_cast<int>(list.count), "cannot list USB devices");
    }
    for (ssize_t i = 0; i < list.count && !h; ++i) {
      h = try_kit(list.devices[i], serial, seen, denied, found_serial);
      if (h) at = where(list.devices[i]);
    }
  }
  if (!h) {
    libusb_exit(ctx);
    if (!denied.empty())
      throw UsbError(UsbFailure::NoPermission, "usb: cannot open the device 0403:6014 at " + denied + " (looking for " +
                                                   wanted + "): permission denied.\n" + udev_rule_help());
    throw UsbError(UsbFailure::NotFound, "usb: no " + wanted + " (0403:6014) is connected" +
                                             (seen.empty() ? "" : " (seen" + seen.substr(1) + ")"));
  }
  try {
    claim(h, at);
  } catch (...) {
    libusb_close(h);
    libusb_exit(ctx);
    throw;
  }
  return std::make_unique<LibusbTransport>(ctx, h, at, found_serial, timeout_ms);
}

std::string udev_rule_help() {
  return "Let non-root users open the kit: put this line into /etc/udev/rules.d/52-omniradar.rules\n  " +
         std::string(kUdevRule) +
         "\nthen run `sudo udevadm control --reload-rules && sudo udevadm trigger` and replug the kit.";
}

const char* failure_name(UsbFailure failure) {
  switch (failure) {
    case UsbFailure::NotFound:
      return "not found";
    case UsbFailure::Busy:
      return "busy";
    case UsbFailure::NoPermission:
      return "no permission";
    case UsbFailure::Disconnected:
      return "disconnected";
    case UsbFailure::Timeout:
      return "timeout";
    case UsbFailure::Protocol:
      return "protocol error";
    case UsbFailure::Io:
      return "I/O error";
  }
  return "?";
}

}  // namespace omni::usb
