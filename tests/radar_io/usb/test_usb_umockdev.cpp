// The usb source against an emulated kit on an emulated USB bus (umockdev, tests/usb/): the
// real libusb layer, the FTDI set-up, the register protocol, streaming, glitches and a cable
// pull. Runs under umockdev-wrapper (see tests/CMakeLists.txt).

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <complex>

#include "radar_io/usb/feed.hpp"
#include "radar_io/usb/protocol.hpp"
#include "radar_io/usb/source.hpp"
#include "radar_io/usb/vco.hpp"
#include "support/usb_kit/umockdev_kit.hpp"

namespace omni {
namespace {

using test::Glitch;
using test::KitModel;
using test::UmockdevKit;

constexpr double kTSweep_s = 1e-3;  // 25000 samples, 12500 bytes per sweep: quick to stream
constexpr int kSamples = 25000;

UsbKitOptions quick_options(int n_sweeps) {
  UsbKitOptions o;
  o.serial = "RDK00042";
  o.n_sweeps = n_sweeps;
  o.reset_hold_s = 0.01;
  o.timeout_s = 0.3;
  o.reconnect_min_s = 0.05;
  o.reconnect_max_s = 0.2;
  return o;
}

RadarParams radar_params() {
  RadarParams p;
  p.t_sweep_s = kTSweep_s;
  return p;
}

// Sweep k of a message must hold the kit's FIFO words of `payload` unchanged (whole words).
void expect_sweep_data(const RadarEcho& echo, int k, const std::vector<std::uint8_t>& payload) {
  ASSERT_EQ(payload.size(), 4u * kSamples / 8);
  const std::size_t first = static_cast<std::size_t>(k) * kSamples / 8;
  for (std::size_t w = 0; w < payload.size() / 4; ++w)
    ASSERT_EQ(echo.packed_echo[first + w], usb::load_le32(payload, 4 * w)) << "sweep " << k << " word " << w;
}

TEST(UsbUmockdev, SetsUpTheKitAsDocumentedAndStreams) {
  UmockdevKit kit{KitModel{}};
  std::vector<std::string> events;
  UsbEchoSource source(quick_options(3), radar_params(), [&](const std::string& e) { events.push_back(e); });
  EXPECT_FALSE(kit.kernel_driver_bound()) << "ftdi_sio must be detached";
  EXPECT_TRUE(kit.claimed());

  std::vector<RadarEcho> echoes;
  for (int i = 0; i < 4; ++i) {
    auto e = source.next_echo();
    ASSERT_TRUE(e);
    echoes.push_back(std::move(*e));
  }
  for (int a = 0; a < 4; ++a) {
    const RadarEcho& e = echoes[static_cast<std::size_t>(a)];
    EXPECT_EQ(e.n_sweeps, 3);
    EXPECT_DOUBLE_EQ(e.t_sweep_s, kTSweep_s);
    EXPECT_EQ(e.ric_config, usb::kDefaultRicConfig);
    ASSERT_EQ(e.packed_echo.size(), 3u * kSamples / 8);
    for (int k = 0; k < 3; ++k)
      expect_sweep_data(e, k, kit.with_model([&](KitModel& m) { return m.sweep_payload(a, k); }));
    if (a > 0) {
      EXPECT_GT(e.stamp_s, echoes[static_cast<std::size_t>(a) - 1].stamp_s);
    }
  }
  const double now_s = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  EXPECT_NEAR(echoes.back().stamp_s, now_s, 60.0) << "stamps are host wall-clock seconds";

  kit.with_model([&](KitModel& m) {
    EXPECT_TRUE(m.errors().empty()) << m.errors().front();
    // FTDI synchronous FIFO set-up, in the documented order, before anything else.
    const std::vector<std::pair<int, int>> ftdi = {{0x0B, 0x40FF}, {0x00, 1}, {0x00, 2}, {0x09, 2},
                                                   {0x02, 0},      {0x00, 1}, {0x00, 2}};
    ASSERT_GE(m.controls().size(), ftdi.size());
    for (std::size_t i = 0; i < ftdi.size(); ++i) {
      EXPECT_EQ(m.controls()[i].request_type, 0x40);
      EXPECT_EQ(m.controls()[i].request, ftdi[i].first) << i;
      EXPECT_EQ(m.controls()[i].value, ftdi[i].second) << i;
    }
    EXPECT_EQ(m.controls()[4].index, 0x0101);
    // Control register: enable + reset high, reset low, high; clock pulse; bit 5; pulse; LED;
    // then the RIC byte 0 (0x06: bit 7 clear, bit 2 set) keeps bit 5 and pulses again.
    std::vector<std::uint32_t> control;
    for (const auto& w : m.writes())
      if (w.address == usb::kRegControl) control.push_back(w.value);
    const std::vector<std::uint32_t> expected = {0x0C, 0x04, 0x0C, 0x4C, 0x0C, 0x2C,
                                                 0x6C, 0x2C, 0x2E, 0x2E, 0x6E, 0x2E};
    EXPECT_EQ(control, expected);
    EXPECT_EQ(m.vco_table(), usb::vco_dac_codes(usb::default_vco_triangle_v()));
    EXPECT_EQ(m.sweep_bytes(), 12500u);
    EXPECT_EQ(m.f_acq_hz(), 25e6);
    ASSERT_NE(m.ric_config(), nullptr);
    EXPECT_EQ(*m.ric_config(), usb::parse_ric_config(usb::kDefaultRicConfig));
    EXPECT_EQ(m.ric_frames(), 2);  // sent twice, as the vendor does
  });
  const UsbSourceStats s = source.stats();
  EXPECT_EQ(s.ric_readback, "06FE0069607AC0000000002C0000000001DC64");
  EXPECT_EQ(s.firmware_version, KitModel::kFirmwareVersion);
  EXPECT_EQ(s.corrupt_headers + s.lost_sweeps + s.timeouts + s.disconnects + s.malformed_packets, 0);
  EXPECT_EQ(s.echoes, 4);
  EXPECT_TRUE(kit.unknown_requests().empty());
  ASSERT_FALSE(events.empty());
  EXPECT_NE(events.front().find("RIC read-back 06FE0069607AC0000000002C0000000001DC64"), std::string::npos)
      << events.front();
}

TEST(UsbUmockdev, ResynchronisesAfterCorruptHeaders) {
  KitModel model;
  model.add_glitch(0, 1, Glitch::CorruptToken);
  model.add_glitch(1, 2, Glitch::BadLength);
  UmockdevKit kit{std::move(model)};
  UsbEchoSource source(quick_options(4), radar_params());
  // Acquisition 0 loses sweep 1, acquisition 1 sweep 2: each splits into two messages.
  const std::vector<std::pair<int, std::vector<int>>> expected = {
      {0, {0}}, {0, {2, 3}}, {1, {0, 1}}, {1, {3}}, {2, {0, 1, 2, 3}}};
  double stamp0 = 0.0;
  for (const auto& [acq, sweeps] : expected) {
    const auto e = source.next_echo();
    ASSERT_TRUE(e);
    ASSERT_EQ(e->n_sweeps, sweeps.size());
    if (acq == 0 && sweeps.front() == 0) stamp0 = e->stamp_s;
    if (acq == 0 && sweeps.front() == 2) {
      EXPECT_NEAR(e->stamp_s - stamp0, 2 * kTSweep_s, 1e-6);  // epoch seconds: 0.24 us steps
    }
    for (std::size_t k = 0; k < sweeps.size(); ++k)
      expect_sweep_data(*e, static_cast<int>(k),
                        kit.with_model([&](KitModel& m) { return m.sweep_payload(acq, sweeps[k]); }));
  }
  const UsbSourceStats s = source.stats();
  EXPECT_EQ(s.corrupt_headers, 2);
  EXPECT_EQ(s.resyncs, 2);
  EXPECT_EQ(s.lost_sweeps, 2);
  EXPECT_EQ(s.timeouts, 0);
  EXPECT_EQ(s.disconnects, 0);
  kit.with_model([](KitModel& m) { EXPECT_TRUE(m.errors().empty()); });
}

TEST(UsbUmockdev, RestartsTheStreamAfterAnAbortedTransfer) {
  KitModel model;
  model.add_glitch(0, 1, Glitch::Abort);  // the firmware stops half-way through sweep 1
  UmockdevKit kit{std::move(model)};
  UsbEchoSource source(quick_options(3), radar_params());
  const auto first = source.next_echo();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->n_sweeps, 1);  // sweep 0 survives
  expect_sweep_data(*first, 0, kit.with_model([](KitModel& m) { return m.sweep_payload(0, 0); }));
  const auto second = source.next_echo();
  ASSERT_TRUE(second);
  EXPECT_EQ(second->n_sweeps, 3);
  for (int k = 0; k < 3; ++k)
    expect_sweep_data(*second, k, kit.with_model([&](KitModel& m) { return m.sweep_payload(1, k); }));
  const UsbSourceStats s = source.stats();
  EXPECT_EQ(s.timeouts, 1);
  EXPECT_EQ(s.lost_sweeps, 2);
  EXPECT_EQ(s.disconnects, 0);
  kit.with_model([](KitModel& m) {
    EXPECT_TRUE(m.errors().empty());
    // After the stall the host switched the stream off before starting acquisition 1.
    std::vector<std::uint32_t> stream;
    for (const auto& w : m.writes())
      if (w.address == usb::kRegStream || w.address == usb::kRegAcquire) stream.push_back(w.value);
    const std::vector<std::uint32_t> expected = {usb::kVcoTableDone, 1, 3u << 8 | 1, 0, 1, 3u << 8 | 1};
    ASSERT_GE(stream.size(), expected.size());
    EXPECT_EQ(std::vector<std::uint32_t>(stream.begin(), stream.begin() + 6), expected);
  });
}

TEST(UsbUmockdev, ReopensAKitThatKeepsStalling) {
  KitModel model;
  for (int a = 0; a < 3; ++a) model.add_glitch(a, 0, Glitch::Abort);  // three stalls in a row
  UmockdevKit kit{std::move(model)};
  UsbEchoSource source(quick_options(2), radar_params());
  const auto e = source.next_echo();  // acquisition 3, after the kit was opened again
  ASSERT_TRUE(e);
  EXPECT_EQ(e->n_sweeps, 2);
  for (int k = 0; k < 2; ++k)
    expect_sweep_data(*e, k, kit.with_model([&](KitModel& m) { return m.sweep_payload(3, k); }));
  const UsbSourceStats s = source.stats();
  EXPECT_EQ(s.timeouts, 3);
  EXPECT_EQ(s.disconnects, 1);
  EXPECT_EQ(s.reconnects, 1);
  EXPECT_NE(s.last_error.find("stalled 3 acquisitions in a row"), std::string::npos) << s.last_error;
  kit.with_model([](KitModel& m) {
    int bitmode = 0;
    for (const auto& c : m.controls()) bitmode += c.request == usb::kFtdiSetBitMode;
    EXPECT_EQ(bitmode, 2);
  });
}

// The kit's messages go through the same raw chain as bags: the synthetic target shows at its
// range in both halves and both receivers, with the Rx2 phase offset the emulator put in.
TEST(UsbUmockdev, DecodesThroughTheRawChainToTheTargetRange) {
  test::SynthTone tone;
  tone.range_m = 1.2;
  tone.doa_phase_rad = 0.6;
  UmockdevKit kit{KitModel{tone}};
  UsbEchoSource source(quick_options(2), radar_params());
  const auto echo = source.next_echo();
  ASSERT_TRUE(echo);
  const EchoToSweeps decode = range_profile_decoder(radar_params(), RangeFftOptions{});
  std::vector<StampedSweep> sweeps;
  std::string error;
  ASSERT_TRUE(decode(*echo, sweeps, error)) << error;
  ASSERT_EQ(sweeps.size(), 2u);
  EXPECT_NEAR(sweeps[1].stamp_s - sweeps[0].stamp_s, kTSweep_s, 1e-6);
  for (const StampedSweep& s : sweeps) {
    const RangeProfile& p = s.profile;
    ASSERT_GT(p.bin_m, 0.0);
    const auto peak = [&](const std::vector<cfloat>& v) {
      int best = static_cast<int>(0.3 / p.bin_m);  // past the muted near range
      for (int k = best; k < p.size(); ++k)
        if (std::abs(v[static_cast<std::size_t>(k)]) > std::abs(v[static_cast<std::size_t>(best)])) best = k;
      return best;
    };
    for (const auto* half : {&p.rx1_up, &p.rx2_up, &p.rx1_down, &p.rx2_down})
      EXPECT_NEAR(peak(*half) * p.bin_m, tone.range_m, 1.5 * p.bin_m);
    const auto k_up = static_cast<std::size_t>(peak(p.rx1_up)), k_down = static_cast<std::size_t>(peak(p.rx1_down));
    EXPECT_NEAR(std::arg(p.rx1_up[k_up] * std::conj(p.rx2_up[k_up])), -tone.doa_phase_rad, 0.2);
    EXPECT_NEAR(std::arg(p.rx1_down[k_down] * std::conj(p.rx2_down[k_down])), -tone.doa_phase_rad, 0.2);
  }
}

}  // namespace
}  // namespace omni
