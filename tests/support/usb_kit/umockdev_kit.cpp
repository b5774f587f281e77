#include "support/usb_kit/umockdev_kit.hpp"

#include "support/usb_kit/umockdev_kit_state.hpp"

#include <umockdev.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace omni::test {
namespace {

std::string read_description() {
  const std::string path = std::string(OMNI_SOURCE_DIR) + "/tests/data/ft232h.umockdev";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The value of the first line starting with `prefix` ("A: serial=").
std::string field(const std::string& text, const std::string& prefix) {
  const auto at = text.find("\n" + prefix);
  if (at == std::string::npos) throw std::runtime_error("device description lacks '" + prefix + "'");
  const auto begin = at + 1 + prefix.size();
  std::string value = text.substr(begin, text.find('\n', begin) - begin);
  if (value.ends_with("\\n")) value.resize(value.size() - 2);  // sysfs values end with a newline
  return value;
}

void replace_field(std::string& text, const std::string& prefix, const std::string& value) {
  const auto begin = text.find("\n" + prefix) + 1 + prefix.size();
  text = text.substr(0, begin) + value + "\\n" + text.substr(text.find('\n', begin));
}

std::vector<std::uint8_t> bytes_of(const std::string& s) {
  return {s.begin(), s.end()};
}

}  // namespace

UmockdevKit::UmockdevKit(KitModel model, DeviceIdentity identity) : model_(std::move(model)) {
  description_.assign(1, '\n');  // a line start before the first field too
  description_ += read_description();
  if (!identity.product.empty()) replace_field(description_, "A: product=", identity.product);
  if (!identity.serial.empty()) replace_field(description_, "A: serial=", identity.serial);
  sysfs_path_ = "/sys" + field(description_, "P: ");
  devnode_ = "/dev/" + field(description_, "N: ");
  manufacturer_ = bytes_of(field(description_, "A: manufacturer="));
  product_ = bytes_of(field(description_, "A: product="));
  serial_ = bytes_of(field(description_, "A: serial="));
  testbed_ = umockdev_testbed_new();
  if (!umockdev_in_mock_environment())
    throw std::runtime_error("not running under umockdev's preload library: start the test with umockdev-wrapper");
  handler_ = umockdev_ioctl_base_new();
  g_signal_connect(handler_, "handle-ioctl", G_CALLBACK(&UmockdevKit::on_ioctl), this);
  g_signal_connect(handler_, "client-vanished", G_CALLBACK(&UmockdevKit::on_vanished), this);
  attach();
}

UmockdevKit::~UmockdevKit() {
  GError* error = nullptr;
  if (!disconnected_) umockdev_testbed_detach_ioctl(testbed_, devnode_.c_str(), &error);
  if (error) g_error_free(error);
  g_object_unref(handler_);
  g_object_unref(testbed_);
  for (auto& [client, state] : clients_) delete state;
}

void UmockdevKit::attach() {
  GError* error = nullptr;
  if (!umockdev_testbed_add_from_string(testbed_, description_.c_str() + 1, &error) ||
      !umockdev_testbed_attach_ioctl(testbed_, devnode_.c_str(), handler_, &error)) {
    std::string what = error ? error->message : "unknown error";
    if (error) g_error_free(error);
    throw std::runtime_error("umockdev: cannot add the FT232H: " + what);
  }
}

void UmockdevKit::unplug() {
  {
    std::lock_guard lock(mutex_);
    disconnected_ = true;
    claimed_ = false;
  }
  GError* error = nullptr;
  umockdev_testbed_detach_ioctl(testbed_, devnode_.c_str(), &error);
  if (error) g_error_free(error);
  umockdev_testbed_uevent(testbed_, sysfs_path_.c_str(), "remove");
  umockdev_testbed_remove_device(testbed_, sysfs_path_.c_str());
}

void UmockdevKit::replug() {
  {
    std::lock_guard lock(mutex_);
    model_.power_on_reset();
    disconnected_ = false;
    driver_bound_ = true;
  }
  attach();
  umockdev_testbed_uevent(testbed_, sysfs_path_.c_str(), "add");
}

void UmockdevKit::set_claimed_elsewhere(bool claimed) {
  std::lock_guard lock(mutex_);
  claimed_elsewhere_ = claimed;
}

bool UmockdevKit::kernel_driver_bound() {
  std::lock_guard lock(mutex_);
  return driver_bound_;
}

bool UmockdevKit::claimed() {
  std::lock_guard lock(mutex_);
  return claimed_;
}

std::string UmockdevKit::root_dir() const {
  return umockdev_testbed_get_root_dir(testbed_);
}

std::string UmockdevKit::devnode_file() const {
  return std::string(umockdev_testbed_get_root_dir(testbed_)) + devnode_;
}

std::vector<unsigned long> UmockdevKit::unknown_requests() {
  std::lock_guard lock(mutex_);
  return unknown_;
}

int UmockdevKit::on_ioctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, void* self) {
  return static_cast<UmockdevKit*>(self)->handle(client);
}

void UmockdevKit::on_vanished(UMockdevIoctlBase*, UMockdevIoctlClient* client, void* self) {
  auto* kit = static_cast<UmockdevKit*>(self);
  std::lock_guard lock(kit->mutex_);
  if (const auto it = kit->clients_.find(client); it != kit->clients_.end()) {
    delete it->second;
    kit->clients_.erase(it);
  }
}

}  // namespace omni::test
