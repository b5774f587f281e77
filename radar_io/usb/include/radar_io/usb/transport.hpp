#pragma once
// The thin USB layer under the kit's protocol: the few FTDI operations the kit needs (vendor
// control requests, bulk OUT, bulk IN), and opening the kit with libusb-1.0.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

namespace omni::usb {

// Why a USB operation failed. NotFound, Busy and NoPermission come from opening; Disconnected
// from a cable pull; Protocol from a reply the kit should not have sent.
enum class UsbFailure { NotFound, Busy, NoPermission, Disconnected, Timeout, Protocol, Io };

// A failed USB operation; what() is a complete sentence for the user (with the udev rule to
// install for NoPermission).
class UsbError : public std::runtime_error {
 public:
  UsbError(UsbFailure failure, const std::string& message) : std::runtime_error(message), failure_(failure) {}
  UsbFailure failure() const noexcept { return failure_; }

 private:
  UsbFailure failure_;
};

// "not found", "busy", "no permission", ...
const char* failure_name(UsbFailure failure);

// One opened FT232H: interface 0 claimed, endpoints 0x81 (IN) and 0x02 (OUT). All calls throw
// UsbError (Disconnected when the device is gone).
class UsbTransport {
 public:
  virtual ~UsbTransport() = default;
  // Vendor OUT control request without data (bmRequestType 0x40).
  virtual void control_out(std::uint8_t request, std::uint16_t value, std::uint16_t index) = 0;
  // Writes every byte to bulk OUT (Timeout when the device does not take them in time).
  virtual void bulk_write(std::span<const std::uint8_t> bytes) = 0;
  // One bulk IN transfer into `buffer`: the bytes received, FTDI status bytes included
  // (0 when nothing arrived within timeout_ms).
  virtual std::size_t bulk_read(std::span<std::uint8_t> buffer, int timeout_ms) = 0;
  // "bus 1 address 2 serial RDK00042".
  virtual std::string describe() const = 0;
  // The serial number the device reports.
  virtual std::string serial() const = 0;
};

// Opens the kit with libusb-1.0: the device 0403:6014 whose product string is
// "Omniradar-Radar Kit v3" and, unless `serial` is empty, whose serial number is `serial`.
// Detaches the kernel's ftdi_sio from interface 0 and claims it. Throws UsbError: NotFound
// (naming the near misses seen), NoPermission (with the udev rule), Busy, Io.
std::unique_ptr<UsbTransport> open_kit_libusb(const std::string& serial, int timeout_ms);

// The text printed when the kit cannot be opened for lack of permission: the udev rule from
// the kit documentation and how to install it.
std::string udev_rule_help();

}  // namespace omni::usb
