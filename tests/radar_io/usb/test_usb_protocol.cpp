// The kit's USB protocol as pure functions (docs/usb-protocol.md): register frames, computed register
// values, the FTDI open sequence, the RIC configuration string and the VCO table.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "radar_io/usb/protocol.hpp"
#include "radar_io/usb/ric_config.hpp"
#include "radar_io/usb/vco.hpp"

namespace omni::usb {
namespace {

TEST(UsbProtocol, RegisterWriteFrameIsFourLittleEndianWords) {
  const WriteFrame f = encode_register_write(0x2008050, 0x2E);
  const WriteFrame expected = {0x00, 0x00, 0x00, 0xFC, 0x02, 0x00, 0x00, 0x00,
                               0x50, 0x80, 0x00, 0x02, 0x2E, 0x00, 0x00, 0x00};
  EXPECT_EQ(f, expected);
}

TEST(UsbProtocol, RegisterReadFrameAndReply) {
  const ReadFrame f = encode_register_read(0x2008070);
  const ReadFrame expected = {0x00, 0x00, 0x00, 0xFD, 0x01, 0x00, 0x00, 0x00, 0x70, 0x80, 0x00, 0x02};
  EXPECT_EQ(f, expected);
  const std::uint8_t reply[] = {0x00, 0x00, 0x00, 0xFF, 0x01, 0x00, 0x03, 0x00};
  EXPECT_EQ(parse_register_reply(reply), 0x00030001u);
  const std::uint8_t wrong_token[] = {0x00, 0x00, 0x00, 0xFE, 0x01, 0x00, 0x03, 0x00};
  EXPECT_FALSE(parse_register_reply(wrong_token));
  EXPECT_FALSE(parse_register_reply(std::span(reply).first(7)));
}

TEST(UsbProtocol, SweepRateOfTheDocumentedExample) {
  EXPECT_EQ(vco_length_word(4094), (4093u << 20) | 0xFFFFFu);
  EXPECT_EQ(sweep_rate_word(4094, 5e-3), 858574u);  // "4094 and 5 ms give 858574"
  EXPECT_EQ(sweep_rate_word(4094, 1e-3), 4292870u);
  EXPECT_EQ(vco_length_word(4096), 0xFFFFFFFFu);
  EXPECT_THROW(vco_length_word(4097), std::invalid_argument);
  EXPECT_THROW(sweep_rate_word(4094, 0.0), std::invalid_argument);
}

TEST(UsbProtocol, SweepBytesFromClockAndSweepTime) {
  EXPECT_EQ(sweep_data_bytes(25e6, 5e-3), 62500u);  // the doc's 62500 for 5 ms
  EXPECT_EQ(sweep_data_bytes(25e6, 1e-3), 12500u);
  EXPECT_EQ(sweep_data_bytes(25e6, 502e-6), 6275u);  // 25e6 * 502e-6 lands just below 12550
  EXPECT_EQ(PllCounters{}.f_acq_hz(), 25e6);
}

TEST(UsbProtocol, ReferenceClockCounterWrites) {
  const std::vector<RegisterWrite> expected = {
      {kRegPllSelect, 0x40}, {kRegPllValue, 1},                                              // N = 1
      {kRegPllSelect, 0x01}, {kRegPllValue, 6},  {kRegPllSelect, 0x11}, {kRegPllValue, 6},   // M = 6
      {kRegPllSelect, 0x04}, {kRegPllValue, 12}, {kRegPllSelect, 0x14}, {kRegPllValue, 12},  // C0 = 12
  };
  EXPECT_EQ(pll_counter_writes(PllCounters{}), expected);
}

TEST(UsbProtocol, FtdiOpenSequenceAsDocumented) {
  const std::vector<FtdiRequest> expected = {
      {0x0B, 0x40FF, 1, 50}, {0x00, 1, 1, 0}, {0x00, 2, 1, 0}, {0x09, 2, 1, 0},
      {0x02, 0, 0x0101, 0},  {0x00, 1, 1, 0}, {0x00, 2, 1, 0},
  };
  EXPECT_EQ(ftdi_open_sequence(), expected);
}

TEST(UsbRicConfig, ParsesHexSkippingSeparators) {
  const RicConfig c = parse_ric_config(kDefaultRicConfig);
  EXPECT_EQ(c[0], 0x06);
  EXPECT_EQ(c[1], 0xFE);
  EXPECT_EQ(c[18], 0x64);
  EXPECT_EQ(hex_digits(c), "06FE0069607AC0000000002C0000000001DC64");
  EXPECT_EQ(dashed_hex(c), kDefaultRicConfig);
  EXPECT_EQ(parse_ric_config("06 fe 00 69 60 7a c0 00 00 00 00 2c 00 00 00 00 01 dc 64"), c);
  EXPECT_EQ(parse_ric_config("06FE0069607AC0000000002C0000000001DC64"), c);
}

TEST(UsbRicConfig, RejectsTheWrongNumberOfDigits) {
  try {
    parse_ric_config("06-FE-00");
    FAIL() << "accepted 3 bytes";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("has 6 hex digits, expected 38"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_ric_config(std::string(kDefaultRicConfig) + "-0"), std::invalid_argument);
}

TEST(UsbVco, DefaultTriangleHas4094SamplesFrom0To3Volts) {
  const auto v = default_vco_triangle_v();
  ASSERT_EQ(v.size(), 4094u);
  EXPECT_EQ(v.front(), 0.0);
  EXPECT_EQ(v[2046], 3.0);
  EXPECT_EQ(v[2047], 3.0);
  EXPECT_EQ(v.back(), 0.0);
  for (std::size_t i = 1; i < 2047; ++i) EXPECT_GT(v[i], v[i - 1]);
  for (std::size_t i = 0; i < 2047; ++i) EXPECT_EQ(v[i], v[4093 - i]);
}

TEST(UsbVco, DacCodesRoundToTwelveBits) {
  const double volts[] = {0.0, 3.0, 1.5, 3.0 / 4095 * 0.49, 3.0 / 4095 * 0.51};
  const std::vector<std::uint16_t> expected = {0, 4095, 2048, 0, 1};
  EXPECT_EQ(vco_dac_codes(volts), expected);
  const double bad[] = {0.0, 3.01};
  EXPECT_THROW(vco_dac_codes(bad), std::invalid_argument);
  EXPECT_THROW(vco_dac_codes(std::span<const double>(volts, 1)), std::invalid_argument);
}

TEST(UsbVco, UploadOrderEnableLengthSamplesThenDone) {
  const std::uint16_t codes[] = {0, 2048, 4095};
  const std::vector<RegisterWrite> expected = {
      {kRegVcoEnable, 1},       {kRegVcoLength, (2u << 20) | 0xFFFFFu},
      {kRegVcoTable, 0},        {kRegVcoTable + 4, 2048},
      {kRegVcoTable + 8, 4095}, {kRegAcquire, 4},
  };
  EXPECT_EQ(vco_upload_writes(codes, 1), expected);
}

class VcoFile : public ::testing::Test {
 protected:
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("omni_test_vco_table_" + std::to_string(::getpid()) + ".txt");
  void write(const std::string& text) { std::ofstream(path) << text; }
  void TearDown() override { std::filesystem::remove(path); }
};

TEST_F(VcoFile, ReadsNumbersCommasAndComments) {
  write("# measured curve\n0.0, 0.5 1.0\n1.5;2.0 # rising\n\n3.0\n");
  const std::vector<double> expected = {0.0, 0.5, 1.0, 1.5, 2.0, 3.0};
  EXPECT_EQ(load_vco_table(path), expected);
}

TEST_F(VcoFile, NamesTheLineOfABadValue) {
  write("0.0 1.0\n2.0 abc\n");
  try {
    load_vco_table(path);
    FAIL() << "accepted 'abc'";
  } catch (const VcoTableError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ":2: 'abc' is not a number");
  }
  write("0.0 1.0\n3.5\n");
  EXPECT_THROW(load_vco_table(path), VcoTableError);
  write("1.0\n");
  EXPECT_THROW(load_vco_table(path), VcoTableError);
}

}  // namespace
}  // namespace omni::usb
