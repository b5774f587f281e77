// Bag reading and writing on Debian's rosbag_storage: a bag written by python3-rosbag (an
// independent writer) read back, our writer read back by us and by python3-rosbag, and the
// damaged bags a recording leaves behind (cut short, killed recorder).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "radar_io/bag/reader.hpp"
#include "radar_io/bag/writer.hpp"
#include "radar_io/core/pose2.hpp"
#include "support/bag_test_support.hpp"

namespace omni {
namespace {

namespace fs = std::filesystem;

std::map<BagTopicKind, long> read_all(BagReader& reader) {
  std::map<BagTopicKind, long> n;
  BagMessage m;
  while (reader.next(m)) ++n[m.kind];
  return n;
}

// First `bytes` of `from` into `to`.
void copy_prefix(const std::string& from, const std::string& to, std::uintmax_t bytes) {
  std::ifstream in(from, std::ios::binary);
  std::vector<char> data(bytes);
  in.read(data.data(), static_cast<std::streamsize>(bytes));
  std::ofstream(to, std::ios::binary).write(data.data(), static_cast<std::streamsize>(bytes));
}

// A python3-rosbag bag shared by the tests below (written once: the script takes seconds).
class PythonBagFile : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    nlohmann::json spec = test::default_bag_spec();
    spec["duration_s"] = 2.0;
    spec["compression"] = "none";
    spec["chunk_threshold"] = 64 * 1024;
    spec["faults"] = {{"undecodable_radar_at_s", {0.5}}};
    const test::PythonBag bag = test::python_bag(spec);
    path_ = bag.path;
    summary_ = bag.summary;
  }
  static std::string path_;
  static nlohmann::json summary_;
};
std::string PythonBagFile::path_;
nlohmann::json PythonBagFile::summary_;

TEST(BagMessageTypes, RadarEchoMatchesTheContract) {
  const RosMessageType& t = ros_message_type(BagTopicKind::Radar);
  EXPECT_EQ(t.datatype, "omniradar/RadarEcho");
  EXPECT_EQ(t.md5sum, "f452cab5a434d664e23178fbbb3e03ad");
  EXPECT_EQ(t.definition.rfind(
                "Header header\nstring ric_config\nuint8 n_sweeps\nfloat64 t_sweep\nuint32[] packed_echo\n", 0),
            0u);
  EXPECT_NE(t.definition.find("MSG: std_msgs/Header\n"), std::string::npos);
  EXPECT_EQ(ros_message_type(BagTopicKind::Odometry).datatype, "nav_msgs/Odometry");
  EXPECT_EQ(ros_message_type(BagTopicKind::Tf).datatype, "tf2_msgs/TFMessage");
  EXPECT_EQ(ros_message_type(BagTopicKind::Map).datatype, "nav_msgs/OccupancyGrid");
}

TEST_F(PythonBagFile, ReadsThroughTheIndexInTimeOrder) {
  ASSERT_FALSE(summary_.is_null());
  BagReader reader(path_, BagOptions{});
  EXPECT_TRUE(reader.status().indexed);
  std::map<std::string, long> listed;
  for (const BagTopicInfo& t : reader.topics()) listed[t.topic + " " + t.datatype] += t.messages;
  // The undecodable message shares the RadarEcho connection (python3-rosbag: one per topic).
  EXPECT_EQ(listed["/omniradar_node/radar_raw omniradar/RadarEcho"], summary_["radar"].get<long>() + 1);
  EXPECT_EQ(listed["/odom nav_msgs/Odometry"],
            summary_["odometry"].get<long>() + summary_["odometry_repeats"].get<long>());

  BagMessage m;
  double last_time = -1.0;
  long radar = 0;
  while (reader.next(m)) {
    EXPECT_GE(m.record_time_s, last_time);
    last_time = m.record_time_s;
    if (m.kind != BagTopicKind::Radar) continue;
    ++radar;
    EXPECT_EQ(m.echo.n_sweeps, 2);
    EXPECT_DOUBLE_EQ(m.echo.t_sweep_s, 0.0005);
    EXPECT_EQ(m.echo.ric_config, "06-FE-00-69-60-7A-C0-00-00-00-00-2C-00-00-00-00-01-DC-64");
    EXPECT_EQ(m.echo.packed_echo.size(), 2u * 12500u / 8u + 16u);  // data words + padding
    EXPECT_NEAR(m.record_time_s - m.echo.stamp_s, 0.001, 1e-6);
  }
  EXPECT_EQ(radar, summary_["radar"]);
  EXPECT_EQ(reader.status().undecodable, 1);  // the std_msgs/String bytes
  EXPECT_EQ(reader.status().wrong_type, 0);
  EXPECT_FALSE(reader.status().stopped_early);
  EXPECT_DOUBLE_EQ(reader.progress(), 1.0);
}

TEST_F(PythonBagFile, OdometryAndTfValuesArriveAsWritten) {
  BagReader reader(path_, BagOptions{});
  BagMessage m;
  bool odom_seen = false, tf_seen = false;
  while (reader.next(m) && !(odom_seen && tf_seen)) {
    if (m.kind == BagTopicKind::Odometry && !odom_seen) {
      odom_seen = true;  // t = 0: odom -> base = (map -> odom)^-1 * start, map -> odom = (0.4, -0.3, 8 deg)
      const Pose2 expect = between({0.4, -0.3, 8.0 * M_PI / 180.0}, {0.0, 0.0, 0.0});
      EXPECT_EQ(m.odometry.frame_id, "odom");
      EXPECT_EQ(m.odometry.child_frame_id, "base_footprint");
      EXPECT_NEAR(m.odometry.stamp_s, 1000.0, 1e-9);
      EXPECT_NEAR(m.odometry.position.x(), expect.x_m, 1e-12);
      EXPECT_NEAR(m.odometry.position.y(), expect.y_m, 1e-12);
      EXPECT_NEAR(2.0 * std::atan2(m.odometry.orientation.z(), m.odometry.orientation.w()), expect.yaw_rad, 1e-12);
    }
    if (m.kind == BagTopicKind::Tf && !tf_seen) {
      tf_seen = true;
      ASSERT_EQ(m.transforms.size(), 1u);
      EXPECT_EQ(m.transforms[0].frame_id, "map");
      EXPECT_EQ(m.transforms[0].child_frame_id, "odom");
      EXPECT_NEAR(m.transforms[0].position.x(), 0.4, 1e-12);
    }
  }
  EXPECT_TRUE(odom_seen && tf_seen);
}

TEST_F(PythonBagFile, CutShortMidChunkIsReadUpToTheCut) {
  const std::uintmax_t size = fs::file_size(path_);
  const std::string cut = test::test_folder() + "/cut.bag";
  copy_prefix(path_, cut, size * 6 / 10);
  BagReader whole(path_, BagOptions{});
  const long all = read_all(whole)[BagTopicKind::Radar];
  BagReader reader(cut, BagOptions{});
  EXPECT_FALSE(reader.status().indexed);
  EXPECT_NE(reader.status().index_problem.find("cut short"), std::string::npos) << reader.status().index_problem;
  const long radar = read_all(reader)[BagTopicKind::Radar];
  EXPECT_GT(radar, all / 3);
  EXPECT_LT(radar, all);
  EXPECT_TRUE(reader.status().stopped_early);
  EXPECT_NE(reader.status().stop_reason.find("byte "), std::string::npos) << reader.status().stop_reason;
  EXPECT_GT(reader.progress(), 0.9);
}

TEST(BagReaderErrors, NotABagAndMissingFileNameTheFile) {
  const std::string dir = test::test_folder();
  std::ofstream(dir + "/text.bag") << "hello, not a bag\n";
  try {
    BagReader reader(dir + "/text.bag", BagOptions{});
    ADD_FAILURE() << "no error";
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find("text.bag: not a ROS bag v2.0"), std::string::npos) << e.what();
  }
  try {
    BagReader reader(dir + "/missing.bag", BagOptions{});
    ADD_FAILURE() << "no error";
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.bag: cannot open"), std::string::npos) << e.what();
  }
}

RadarEcho echo_at(double t, std::uint32_t seed) {
  RadarEcho e;
  e.stamp_s = t;
  e.ric_config = "06-FE-00-69-60-7A-C0-00-00-00-00-2C-00-00-00-00-01-DC-64";
  e.n_sweeps = 1;
  e.t_sweep_s = 0.0005;
  e.packed_echo.resize(1563);
  for (std::size_t i = 0; i < e.packed_echo.size(); ++i)
    e.packed_echo[i] = seed * 2654435761u + static_cast<std::uint32_t>(i);
  return e;
}

void write_run(BagWriter& writer, int n) {
  for (int i = 0; i < n; ++i) {
    const double t = 0.01 * i;  // starts at 0: the record time is clamped to 1 ns, the stamp is not
    writer.on_odometry(t, to_iso3({0.1 * t, 0.02 * t, 0.3 * t}));
    if (i % 10 == 0) writer.on_map_odom(t, to_iso3({0.5, -0.25, 0.1}));
    writer.on_echo(echo_at(t, static_cast<std::uint32_t>(i)));
  }
}

TEST(BagWriter, RoundTripThroughOurReaderAndPython) {
  const std::string dir = test::test_folder();
  const std::string path = dir + "/recorded.bag";
  {
    BagWriter writer(path, BagOptions{});
    write_run(writer, 50);
    EXPECT_TRUE(fs::exists(path + ".active"));
    writer.close();
    EXPECT_EQ(writer.messages(), 105);
  }
  ASSERT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".active"));
  BagReader reader(path, BagOptions{});
  ASSERT_TRUE(reader.status().indexed);
  BagMessage m;
  int echoes = 0, odoms = 0, tfs = 0;
  while (reader.next(m)) {
    if (m.kind == BagTopicKind::Radar) {
      const RadarEcho want = echo_at(0.01 * echoes, static_cast<std::uint32_t>(echoes));
      EXPECT_NEAR(m.echo.stamp_s, want.stamp_s, 1e-9);
      EXPECT_EQ(m.echo.packed_echo, want.packed_echo);
      EXPECT_EQ(m.echo.ric_config, want.ric_config);
      ++echoes;
    } else if (m.kind == BagTopicKind::Odometry) {
      const double t = 0.01 * odoms;
      Iso3 T;
      ASSERT_TRUE(to_isometry(m.odometry, T));
      EXPECT_TRUE(T.isApprox(to_iso3({0.1 * t, 0.02 * t, 0.3 * t}), 1e-12));
      EXPECT_EQ(m.odometry.frame_id, "odom");
      EXPECT_EQ(m.odometry.child_frame_id, "base_footprint");
      ++odoms;
    } else if (m.kind == BagTopicKind::Tf) {
      ASSERT_EQ(m.transforms.size(), 1u);
      EXPECT_EQ(m.transforms[0].frame_id + ">" + m.transforms[0].child_frame_id, "map>odom");
      ++tfs;
    }
  }
  EXPECT_EQ(echoes, 50);
  EXPECT_EQ(odoms, 50);
  EXPECT_EQ(tfs, 5);
  // The original tools' library reads it too: python3-rosbag lists the thesis layout.
  const std::string check =
      "/usr/bin/python3 -c \"import rosbag,sys; i=rosbag.Bag(sys.argv[1]).get_type_and_topic_info(); "
      "t=i.topics; sys.exit(0 if t['/omniradar_node/radar_raw'].message_count==50 and "
      "t['/omniradar_node/radar_raw'].msg_type=='omniradar/RadarEcho' and "
      "i.msg_types['omniradar/RadarEcho']=='f452cab5a434d664e23178fbbb3e03ad' and "
      "t['/odom'].message_count==50 and t['/tf'].message_count==5 else 1)\" '" +
      path + "'";
  EXPECT_EQ(std::system(check.c_str()), 0);
}

// A recorder killed mid-chunk (no index, the last chunk's sizes never filled in, buffered bytes
// lost): every whole message before the cut is read.
TEST(BagWriter, KilledRecordingIsReadUpToWhereItStopped) {
  const std::string dir = test::test_folder();
  const std::string path = dir + "/killed.bag";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    BagWriter writer(path, BagOptions{});
    write_run(writer, 30);
    _exit(0);  // no close, no stdio flush: like SIGKILL
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  const std::string active = path + ".active";
  ASSERT_TRUE(fs::exists(active));
  BagReader reader(active, BagOptions{});
  EXPECT_FALSE(reader.status().indexed);
  EXPECT_NE(reader.status().index_problem.find("no index"), std::string::npos) << reader.status().index_problem;
  const auto n = read_all(reader);
  EXPECT_GT(n.at(BagTopicKind::Radar), 5);
  EXPECT_LE(n.at(BagTopicKind::Radar), 30);
  EXPECT_TRUE(reader.status().stopped_early);
  EXPECT_NE(reader.status().stop_reason.find("the recording stopped"), std::string::npos)
      << reader.status().stop_reason;
}

}  // namespace
}  // namespace omni
