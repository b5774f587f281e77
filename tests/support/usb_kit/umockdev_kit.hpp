#pragma once
// The RIC60A kit on an emulated USB bus for libusb programs, without hardware. A umockdev
// testbed holds the FT232H's description (tests/data/ft232h.umockdev: sysfs attributes and
// descriptors, so libusb enumerates and opens it), and an ioctl handler answers the usbdevfs
// requests libusb makes on the device node: GETDRIVER / DISCONNECT (ftdi_sio), CLAIMINTERFACE,
// SUBMITURB / REAPURBNDELAY / DISCARDURB for control and bulk transfers, GET_CAPABILITIES.
// Transfers go to a KitModel. Standard GET_DESCRIPTOR string requests are answered from the
// description's manufacturer/product/serial. unplug() / replug() emulate a cable pull.
//
// The process must run under umockdev's preload library (umockdev-wrapper, which CTest uses
// for these tests): the constructor throws std::runtime_error otherwise.

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "support/usb_kit/kit_model.hpp"

typedef struct _UMockdevTestbed UMockdevTestbed;
typedef struct _UMockdevIoctlBase UMockdevIoctlBase;
typedef struct _UMockdevIoctlClient UMockdevIoctlClient;

namespace omni::test {

struct DeviceIdentity {
  std::string product;  // "" = as in the description file
  std::string serial;
};

class UmockdevKit {
 public:
  explicit UmockdevKit(KitModel model, DeviceIdentity identity = {});
  ~UmockdevKit();
  UmockdevKit(const UmockdevKit&) = delete;
  UmockdevKit& operator=(const UmockdevKit&) = delete;

  // Runs `f(model)` under the emulator's lock (the handler runs on umockdev's thread).
  template <class F>
  auto with_model(F f) {
    std::lock_guard lock(mutex_);
    return f(model_);
  }

  // The cable is pulled: pending transfers end with -ESHUTDOWN, later requests fail with ENODEV
  // and the device leaves sysfs and /dev.
  void unplug();
  // Plugged back in: the device is enumerated again in its power-on state (ftdi_sio bound).
  void replug();
  // Another program holds interface 0 (CLAIMINTERFACE answers EBUSY).
  void set_claimed_elsewhere(bool claimed);
  // Whether the kernel driver ftdi_sio is bound to interface 0 (the host must detach it).
  bool kernel_driver_bound();
  // Interface 0 claimed by the client right now.
  bool claimed();
  // The testbed's folder (sysfs, /dev and umockdev's sockets live below it).
  std::string root_dir() const;
  // Path of the emulated device node inside the testbed (for permission tests).
  std::string devnode_file() const;
  // usbdevfs requests the handler did not know (should stay empty).
  std::vector<unsigned long> unknown_requests();

 private:
  struct PendingUrb;
  struct ClientState;
  static int on_ioctl(UMockdevIoctlBase* base, UMockdevIoctlClient* client, void* self);
  static void on_vanished(UMockdevIoctlBase* base, UMockdevIoctlClient* client, void* self);
  int handle(UMockdevIoctlClient* client);
  void submit(UMockdevIoctlClient* client, ClientState& state);
  void control_urb(void* urb_struct);
  void pump(ClientState& state);
  void attach();

  mutable std::mutex mutex_;
  KitModel model_;
  std::string description_, sysfs_path_, devnode_;
  std::vector<std::uint8_t> manufacturer_, product_, serial_;  // UTF-8 of the string descriptors
  UMockdevTestbed* testbed_ = nullptr;
  UMockdevIoctlBase* handler_ = nullptr;
  std::map<UMockdevIoctlClient*, ClientState*> clients_;
  bool disconnected_ = false, driver_bound_ = true, claimed_ = false, claimed_elsewhere_ = false;
  std::vector<unsigned long> unknown_;
};

// The octo_server command line of the emulated kit (KitModel's serial RDK00042) mapped with
// config/default.yaml, poses from `poses` (--poses), maps to `out_prefix`, the kit made quick:
// 1 ms sweeps, 2 per message, a short reset hold. `octo_server` is the program's path. Append
// what a test adds.
inline std::vector<std::string> kit_server_command(const std::string& octo_server, const std::string& poses,
                                                   const std::string& out_prefix) {
  return {octo_server,
          "--config",
          "config/default.yaml",
          "--source",
          "usb:RDK00042",
          "--poses",
          poses,
          "--out",
          out_prefix,
          "--set",
          "radar.t_sweep_s=0.001",
          "--set",
          "radar.usb.n_sweeps=2",
          "--set",
          "radar.usb.reset_hold_s=0.01"};
}

}  // namespace omni::test
