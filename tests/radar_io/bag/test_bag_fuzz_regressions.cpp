// What the bag fuzz harnesses (tests/fuzz/bag, tests/fuzz/bag_message) found, kept as unit
// tests: corrupt length fields must be refused before they allocate, with the message counted as
// undecodable or the scan stopped with a reason.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "radar_io/bag/message_decoder.hpp"
#include "radar_io/bag/reader.hpp"
#include "support/bag_test_support.hpp"

namespace omni {
namespace {

void put_u32(std::string& out, std::uint32_t v) {
  char b[4];
  std::memcpy(b, &v, 4);
  out.append(b, 4);
}

// A ROS header (seq, stamp, frame_id "map") as serialized.
std::string ros_header() {
  std::string h;
  put_u32(h, 7);
  put_u32(h, 100);
  put_u32(h, 0);
  put_u32(h, 3);
  h += "map";
  return h;
}

bool decodes(BagTopicKind kind, const std::string& bytes) {
  BagMessageDecoder decoder;
  BagMessage out;
  return decoder.decode(kind, reinterpret_cast<const std::uint8_t*>(bytes.data()),
                        static_cast<std::uint32_t>(bytes.size()), out);
}

// A RadarEcho of `words` packed words whose length field says `length`.
std::string radar_echo_bytes(std::uint32_t length, std::uint32_t words) {
  std::string m = ros_header();
  put_u32(m, 0);  // ric_config ""
  m += '\1';      // n_sweeps
  const double t_sweep = 0.5e-3;
  m.append(reinterpret_cast<const char*>(&t_sweep), 8);
  put_u32(m, length);
  for (std::uint32_t i = 0; i < words; ++i) put_u32(m, i);
  return m;
}

TEST(BagFuzzRegressions, VectorLengthsBeyondTheMessageAreUndecodableNotAllocated) {
  // The same layout with an honest length decodes: the check does not refuse good messages.
  EXPECT_TRUE(decodes(BagTopicKind::Radar, radar_echo_bytes(3, 3)));
  // fuzz_bag_message: packed_echo of 2^32 - 1 words in a 40-byte message (roscpp resized first).
  EXPECT_FALSE(decodes(BagTopicKind::Radar, radar_echo_bytes(0xFFFFFFFFu, 0)));
  EXPECT_FALSE(decodes(BagTopicKind::Radar, radar_echo_bytes(4, 3)));
  // fuzz_bag_message's first find (corpus/regression_tf_count_357GB): a 4-byte TFMessage whose
  // count 0x9c9c9c9c made roscpp allocate 357 GB of TransformStamped.
  EXPECT_FALSE(decodes(BagTopicKind::Tf, "\x9c\x9c\x9c\x9c"));
  // TFMessage with 2^32 - 1 transforms; OccupancyGrid with 2^31 cells.
  std::string tf;
  put_u32(tf, 0xFFFFFFFFu);
  EXPECT_FALSE(decodes(BagTopicKind::Tf, tf));
  std::string one_tf;  // one transform with empty frame names: the smallest, 76 bytes
  put_u32(one_tf, 1);
  one_tf += std::string(76, '\0');
  EXPECT_TRUE(decodes(BagTopicKind::Tf, one_tf));
  std::string grid = ros_header() + std::string(8 + 4 + 4 + 4 + 56, '\0');
  put_u32(grid, 0x80000000u);
  EXPECT_FALSE(decodes(BagTopicKind::Map, grid));
  std::string empty_grid = ros_header() + std::string(8 + 4 + 4 + 4 + 56, '\0');
  put_u32(empty_grid, 0);
  EXPECT_TRUE(decodes(BagTopicKind::Map, empty_grid));
}

// One bag record: header fields (name=value) and data.
std::string record(const std::vector<std::string>& fields, const std::string& data) {
  std::string header;
  for (const std::string& f : fields) {
    put_u32(header, static_cast<std::uint32_t>(f.size()));
    header += f;
  }
  std::string r;
  put_u32(r, static_cast<std::uint32_t>(header.size()));
  r += header;
  put_u32(r, static_cast<std::uint32_t>(data.size()));
  return r + data;
}

std::string field_u32(const std::string& name, std::uint32_t v) {
  std::string f = name + "=";
  put_u32(f, v);
  return f;
}

TEST(BagFuzzRegressions, CompressedChunkWithAHugeSizeStopsTheScanWithItsReason) {
  // No index (index_pos 0), then one bz2 chunk whose size field claims 4 GiB uncompressed.
  std::string bag = "#ROSBAG V2.0\n";
  bag += record({std::string("index_pos=") + std::string(8, '\0'), field_u32("conn_count", 0),
                 field_u32("chunk_count", 1), "op=\x03"},
                std::string(64, ' '));
  bag += record({"compression=bz2", field_u32("size", 0xFFFFFFFFu), "op=\x05"}, "BZh91AY&SY not really bz2");
  const std::string path = test::test_folder() + "/huge_chunk.bag";
  std::ofstream(path, std::ios::binary) << bag;
  BagReader reader(path, BagOptions{});
  EXPECT_FALSE(reader.status().indexed);
  BagMessage m;
  EXPECT_FALSE(reader.next(m));
  EXPECT_TRUE(reader.status().stopped_early);
  EXPECT_NE(reader.status().stop_reason.find("corrupt size field"), std::string::npos) << reader.status().stop_reason;
}

TEST(BagFuzzRegressions, IndexedBagWithAHugeChunkHeaderLengthIsScannedNotAllocated) {
  // fuzz_bag's find (tests/fuzz/bag/corpus/regression_chunk_header_2GB.bag): the seed bag with the
  // header length of its chunk record at byte 4117 mutated to 1684108389. rosbag_storage's index
  // reader allocated that much before reading; now the record check sends the bag to the scanner,
  // which stops at that record with its reason.
  const std::string path = std::string(OMNI_SOURCE_DIR) + "/tests/fuzz/bag/corpus/regression_chunk_header_2GB.bag";
  BagReader reader(path, BagOptions{});
  EXPECT_FALSE(reader.status().indexed);
  EXPECT_NE(reader.status().index_problem.find("the record at byte 4117 has a header of 1684108389 bytes"),
            std::string::npos)
      << reader.status().index_problem;
  BagMessage m;
  EXPECT_FALSE(reader.next(m));
  EXPECT_TRUE(reader.status().stopped_early);
  EXPECT_NE(reader.status().stop_reason.find("byte 4117"), std::string::npos) << reader.status().stop_reason;
}

TEST(BagFuzzRegressions, AMessageRecordLongerThanItsChunkIsScannedNotAllocated) {
  // fuzz_bag's find (tests/fuzz/bag/corpus/regression_chunk_message_2GB.bag, session 12): one byte
  // of a message record's data length inside an uncompressed chunk mutated, so the record claims
  // 2.7 GB. rosbag_storage's indexed reader copies a message by that length unchecked against
  // its chunk (libFuzzer: out-of-memory); now the record check walks the records of each
  // uncompressed chunk and sends the bag to the scanner, which stops at that record.
  const std::string path = std::string(OMNI_SOURCE_DIR) + "/tests/fuzz/bag/corpus/regression_chunk_message_2GB.bag";
  BagReader reader(path, BagOptions{});
  EXPECT_FALSE(reader.status().indexed);
  EXPECT_NE(reader.status().index_problem.find("past the chunk's end"), std::string::npos)
      << reader.status().index_problem;
  BagMessage m;
  while (reader.next(m)) {
  }
  EXPECT_TRUE(reader.status().stopped_early) << reader.status().stop_reason;
  EXPECT_LE(reader.progress(), 1.0);
}

TEST(BagFuzzRegressions, FileCutInsideItsHeaderRecordEndsAtOnceWithProgressOne) {
  // fuzz_bag's find (tests/fuzz/bag/corpus/regression_file_header_past_end.bag): the seed bag cut
  // to 3310 bytes, inside the 4027 bytes of padding of its file header record. The scanner used
  // to skip past the end of the file: progress() above 1, wrapped size checks, reads past EOF.
  const std::string path = std::string(OMNI_SOURCE_DIR) + "/tests/fuzz/bag/corpus/regression_file_header_past_end.bag";
  BagReader reader(path, BagOptions{});
  EXPECT_FALSE(reader.status().indexed);
  BagMessage m;
  EXPECT_FALSE(reader.next(m));
  EXPECT_LE(reader.progress(), 1.0);
  EXPECT_TRUE(reader.status().stopped_early);
  EXPECT_NE(reader.status().stop_reason.find("ends inside the bag file header record"), std::string::npos)
      << reader.status().stop_reason;
}

TEST(BagFuzzRegressions, AHeaderFieldRunningPastItsRecordIsMalformedNotReadPastTheBuffer) {
  // fuzz_bag's find (tests/fuzz/bag/corpus/regression_header_field_overread.bag): cpp_common's
  // ros::Header::parse trusted a field length and copied 5636 bytes past a 3371-byte buffer
  // (ASan heap-buffer-overflow). The scanner's own field parser refuses such a field: here a
  // connection record whose header says 5000 bytes where 12 follow is not registered, and a
  // chunk whose record header does the same stops the scan as malformed.
  std::string bag = "#ROSBAG V2.0\n";
  bag += record({std::string("index_pos=") + std::string(8, '\0'), field_u32("conn_count", 1),
                 field_u32("chunk_count", 0), "op=\x03"},
                std::string(64, ' '));
  std::string bad_header;
  put_u32(bad_header, 5000);
  bad_header += "type=a/b";
  bag += record({"topic=/odom", field_u32("conn", 0), "op=\x07"}, bad_header);
  std::string bad_field;
  put_u32(bad_field, 5000);
  bad_field += "op=\x05";
  std::string chunk;
  put_u32(chunk, static_cast<std::uint32_t>(bad_field.size()));
  chunk += bad_field;
  put_u32(chunk, 0);
  bag += chunk;
  const std::string path = test::test_folder() + "/overread.bag";
  std::ofstream(path, std::ios::binary) << bag;
  BagReader reader(path, BagOptions{});
  EXPECT_FALSE(reader.status().indexed);
  EXPECT_TRUE(reader.topics().empty());
  BagMessage m;
  EXPECT_FALSE(reader.next(m));
  EXPECT_TRUE(reader.status().stopped_early);
  EXPECT_NE(reader.status().stop_reason.find("malformed record header"), std::string::npos)
      << reader.status().stop_reason;
}

TEST(BagFuzzRegressions, TheSeedBagsStillReadThroughTheirIndexOrToTheirCut) {
  // The record check refuses nothing whole: the seed bag written by BagWriter reads through its
  // index, the bz2 one (python3-rosbag) too, with all 10 messages.
  for (const char* name : {"small_indexed.bag", "small_bz2.bag"}) {
    BagReader reader(std::string(OMNI_SOURCE_DIR) + "/tests/fuzz/bag/corpus/" + name, BagOptions{});
    EXPECT_TRUE(reader.status().indexed) << name << ": " << reader.status().index_problem;
    BagMessage m;
    long n = 0;
    while (reader.next(m)) ++n;
    EXPECT_EQ(n, 10) << name;
  }
}

}  // namespace
}  // namespace omni
