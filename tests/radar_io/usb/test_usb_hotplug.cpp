// The usb source on the emulated bus (tests/support/usb_kit/): unplug and replug while streaming, and the
// reasons it gives when the kit cannot be opened (not found, wrong serial, busy, no permission).

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>

#include "radar_io/usb/protocol.hpp"
#include "radar_io/usb/source.hpp"
#include "support/usb_kit/umockdev_kit.hpp"

namespace omni {
namespace {

using namespace std::chrono_literals;
using test::KitModel;
using test::UmockdevKit;

constexpr auto kPatience = 30s;  // a hang guard, not a timing requirement

UsbKitOptions quick_options(const std::string& serial = "RDK00042") {
  UsbKitOptions o;
  o.serial = serial;
  o.n_sweeps = 2;
  o.reset_hold_s = 0.01;
  o.timeout_s = 0.3;
  o.reconnect_min_s = 0.05;
  o.reconnect_max_s = 0.2;
  return o;
}

RadarParams radar_params() {
  RadarParams p;
  p.t_sweep_s = 1e-3;
  return p;
}

// Reads a source on its own thread, as the live server's source thread does.
class Reader {
 public:
  explicit Reader(UsbEchoSource& source) : source_(source), thread_([this] { run(); }) {}
  ~Reader() {
    source_.request_stop();
    thread_.join();
  }
  // Waits until at least n messages arrived; false after kPatience.
  bool wait_for(std::size_t n) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, kPatience, [&] { return echoes_.size() >= n; });
  }
  std::vector<RadarEcho> echoes() {
    std::lock_guard lock(mutex_);
    return echoes_;
  }

 private:
  void run() {
    while (auto e = source_.next_echo()) {
      std::lock_guard lock(mutex_);
      echoes_.push_back(std::move(*e));
      cv_.notify_all();
    }
  }
  UsbEchoSource& source_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<RadarEcho> echoes_;
  std::thread thread_;
};

template <class Pred>
bool eventually(Pred pred) {
  const auto deadline = std::chrono::steady_clock::now() + kPatience;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

TEST(UsbHotplug, ReconnectsAfterUnplugAndReplug) {
  UmockdevKit kit{KitModel{}};
  std::mutex events_mutex;
  std::vector<std::string> events;
  UsbEchoSource source(quick_options(), radar_params(), [&](const std::string& e) {
    std::lock_guard lock(events_mutex);
    events.push_back(e);
  });
  Reader reader(source);
  ASSERT_TRUE(reader.wait_for(2));

  kit.unplug();
  ASSERT_TRUE(eventually([&] { return source.stats().failed_opens >= 2; }));
  EXPECT_FALSE(source.stats().connected);
  const std::size_t before = reader.echoes().size();
  const int first_after = kit.with_model([](KitModel& m) { return m.acquisitions(); });
  kit.replug();
  ASSERT_TRUE(reader.wait_for(before + 2));
  const auto echoes = reader.echoes();

  const UsbSourceStats s = source.stats();
  EXPECT_EQ(s.disconnects, 1);
  EXPECT_EQ(s.reconnects, 1);
  EXPECT_TRUE(s.connected);
  EXPECT_NE(s.last_error.find("no Omniradar-Radar Kit v3 with serial RDK00042 (0403:6014) is connected"),
            std::string::npos)
      << s.last_error;
  EXPECT_FALSE(kit.kernel_driver_bound()) << "ftdi_sio bound again on replug must be detached again";
  // The first message after the replug is the first acquisition of the power-cycled kit.
  const RadarEcho& e = echoes[before];
  const auto payload = kit.with_model([&](KitModel& m) { return m.sweep_payload(first_after, 0); });
  ASSERT_EQ(e.n_sweeps, 2);
  for (std::size_t w = 0; w < payload.size() / 4; ++w) ASSERT_EQ(e.packed_echo[w], usb::load_le32(payload, 4 * w));
  kit.with_model([](KitModel& m) {
    EXPECT_TRUE(m.errors().empty()) << m.errors().front();
    int bitmode = 0;
    for (const auto& c : m.controls()) bitmode += c.request == usb::kFtdiSetBitMode;
    EXPECT_EQ(bitmode, 2) << "the whole set-up runs again after the replug";
    EXPECT_EQ(m.ric_frames(), 4);
  });
  std::lock_guard lock(events_mutex);
  bool said_lost = false;
  for (const auto& ev : events) said_lost |= ev.find("reconnecting") != std::string::npos;
  EXPECT_TRUE(said_lost);
}

// The reason UsbEchoSource gives when it cannot open the kit (it throws from its constructor).
usb::UsbError open_failure(const UsbKitOptions& options) {
  try {
    UsbEchoSource source(options, radar_params());
  } catch (const usb::UsbError& e) {
    return e;
  }
  ADD_FAILURE() << "the kit opened";
  return usb::UsbError(usb::UsbFailure::Io, "");
}

TEST(UsbOpenErrors, NamesNearMissesWhenNoKitMatches) {
  UmockdevKit kit{KitModel{}, {"FT232H USB FIFO", ""}};
  const usb::UsbError e = open_failure(quick_options());
  EXPECT_EQ(e.failure(), usb::UsbFailure::NotFound);
  EXPECT_NE(std::string(e.what()).find("no Omniradar-Radar Kit v3 with serial RDK00042 (0403:6014) is connected"),
            std::string::npos)
      << e.what();
  EXPECT_NE(std::string(e.what()).find("'FT232H USB FIFO' serial 'RDK00042' at bus 1 address 2"), std::string::npos)
      << e.what();
}

TEST(UsbOpenErrors, ChoosesTheKitBySerial) {
  UmockdevKit kit{KitModel{}};
  const usb::UsbError e = open_failure(quick_options("RDK99999"));
  EXPECT_EQ(e.failure(), usb::UsbFailure::NotFound);
  EXPECT_NE(std::string(e.what()).find("serial 'RDK00042'"), std::string::npos) << e.what();
  UsbEchoSource any(quick_options(""), radar_params());  // no serial: the first kit found
  EXPECT_EQ(any.describe(), "usb");
  EXPECT_NE(any.stats().device.find("serial RDK00042"), std::string::npos);
}

TEST(UsbOpenErrors, SaysWhenAnotherProgramHoldsTheKit) {
  UmockdevKit kit{KitModel{}};
  kit.set_claimed_elsewhere(true);
  const usb::UsbError e = open_failure(quick_options());
  EXPECT_EQ(e.failure(), usb::UsbFailure::Busy);
  EXPECT_NE(std::string(e.what()).find("is busy: another program holds its interface 0"), std::string::npos)
      << e.what();
}

TEST(UsbOpenErrors, PrintsTheUdevRuleWithoutPermission) {
  UmockdevKit kit{KitModel{}};
  const std::string node = kit.devnode_file();
  ASSERT_EQ(chmod(node.c_str(), 0600), 0);
  // Root ignores file modes: open the kit as an unprivileged user instead. The testbed must
  // stay usable for that user (its folders, the ioctl sockets umockdev's preload connects to,
  // the root where libusb's udev monitor binds); only the device node is root's alone.
  const bool root = geteuid() == 0;
  if (root) {
    namespace fs = std::filesystem;
    const fs::path testbed = kit.root_dir();
    ASSERT_EQ(chmod(testbed.c_str(), 01777), 0);  // like /tmp
    for (const auto& entry : fs::recursive_directory_iterator(testbed)) {
      if (entry.is_directory()) chmod(entry.path().c_str(), 0755);
      if (entry.is_socket()) chmod(entry.path().c_str(), 0777);
    }
  }
  if (!root) {
    ASSERT_EQ(chmod(node.c_str(), 0), 0);
  } else {
    ASSERT_EQ(seteuid(65534), 0);
  }
  const usb::UsbError e = open_failure(quick_options());
  if (root) {
    ASSERT_EQ(seteuid(0), 0);
  }
  EXPECT_EQ(e.failure(), usb::UsbFailure::NoPermission) << e.what();
  EXPECT_NE(std::string(e.what()).find("permission denied"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find(usb::kUdevRule), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("/etc/udev/rules.d/"), std::string::npos);
}

}  // namespace
}  // namespace omni
