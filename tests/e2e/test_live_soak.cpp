// A bounded soak of the live server, built with AddressSanitizer and UBSan (CTest label "soak"): a radar
// link streams the default scene at real time for about a minute, injecting a corrupt packet and
// some garbage every second and dropping the connection once, while HTTP clients poll, export
// and save. Nothing may crash or leak; every intact sweep is mapped; corrupt packets are counted;
// the final save holds exactly the map in memory. No timing is asserted.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include "octo_server/config/loader.hpp"
#include "octo_server/export/map_resume.hpp"
#include "octo_server/live/http.hpp"
#include "octo_server/live/map.hpp"
#include "octo_server/live/mapper.hpp"
#include "octo_server/live/saver.hpp"
#include "octo_server/run/source_factory.hpp"
#include "radar_io/link/socket.hpp"
#include "radar_io/link/wire.hpp"
#include "support/octree_compare.hpp"

// Last: httplib.h pulls in <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace omni {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
const std::string kRoot = OMNI_SOURCE_DIR;

constexpr int kLoops = 3;                // the 20 s scene three times: about 60 s of data
constexpr double kDisconnectAtS = 30.0;  // data time of the one dropped connection

struct LinkReport {
  long sweeps_sent = 0;  // intact sweep packets
  long corrupt_sent = 0;
  long connections = 0;
  std::string error;  // why the link stopped early ("" when it streamed everything)
};

// Streams `frames` kLoops times at real time (stamps shifted per loop) with the faults above.
LinkReport run_link(net::Socket listener, const std::vector<Frame>& frames, const std::atomic<bool>& abort) {
  LinkReport r;
  std::uint32_t seq = 0;
  std::string error;
  net::Socket client;
  auto connect = [&] {
    while (!abort && !client.valid()) client = net::accept_tcp(listener, 0.2);
    if (client.valid()) ++r.connections;
  };
  auto send = [&](const std::vector<std::uint8_t>& bytes) {
    if (net::send_all(client, bytes, 10.0, error)) return true;
    r.error = error;
    return false;
  };
  connect();
  const double period_s = frames[1].stamp_s - frames[0].stamp_s;
  const double loop_s = frames.back().stamp_s - frames.front().stamp_s + period_s;
  const auto t0 = Clock::now();
  double next_fault_s = 1.0;
  bool disconnected = false;
  for (int loop = 0; loop < kLoops && !abort; ++loop) {
    for (const Frame& f : frames) {
      if (abort || !client.valid()) break;
      const double t = f.stamp_s + loop * loop_s;
      std::this_thread::sleep_until(t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t)));
      if (t >= next_fault_s) {  // a sweep with a flipped payload byte, and bytes of line noise
        next_fault_s += 1.0;
        auto bad = wire::encode(wire::SweepPacket{t, 0, f.profile}, seq++);
        bad[bad.size() / 2] ^= 0x5A;
        if (!send(bad) || !send(std::vector<std::uint8_t>(37, 0xAA))) return r;
        ++r.corrupt_sent;
      }
      if (!send(wire::encode(pose_sample_of(t, "odom", f.T_world_base), seq++)) ||
          !send(wire::encode(wire::SweepPacket{t, f.sensor_index, f.profile}, seq++)))
        return r;
      ++r.sweeps_sent;
      if (!disconnected && t >= kDisconnectAtS) {  // the cable pull: gone after a whole frame
        disconnected = true;
        client.shutdown();
        client.close();
        connect();
      }
    }
  }
  if (client.valid()) send(wire::encode(wire::EndOfStream{}, seq++));
  return r;
}

TEST(LiveSoak, AMinuteOfFaultsCrashesNothingLosesNothing) {
  const fs::path dir = fs::temp_directory_path() / ("omni_soak_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  net::Socket listener = net::listen_tcp(net::parse_endpoint("127.0.0.1:0"));
  const std::string port = std::to_string(net::local_port(listener));
  AppConfig config =
      load_config(kRoot + "/config/default.yaml", {"output.prefix=" + (dir / "soak").string(), "live.autosave_s=5",
                                                   // longer than the stream: nothing may be dropped
                                                   "live.queue_frames=100000"});

  std::vector<Frame> frames;
  {
    auto sim = open_source(config.source_uri, config);
    while (auto f = sim->next()) frames.push_back(std::move(*f));
  }
  ASSERT_GT(frames.size(), 100u);

  std::atomic<bool> abort{false};
  LinkReport link;
  std::atomic<bool> link_done{false};
  std::thread link_thread([&] {
    link = run_link(std::move(listener), frames, abort);
    link_done = true;
  });

  auto source = open_source("tcp:127.0.0.1:" + port, config);
  LiveMap map(std::make_unique<RadarMap>(config.map));
  LiveMapper mapper(config, *source, map, false);
  MapSaver saver(config, map, [](const RadarMap& m, const SliceGrid&) {
    return nlohmann::json{{"updates", m.n_updates()}};
  });
  LiveHttpServer http(mapper, map, saver, config.map);
  const std::uint16_t http_port = http.bind("127.0.0.1", 0);
  mapper.start();
  http.start();
  saver.start_autosave(config.live.autosave_s);

  // HTTP clients poll and export while the map grows.
  std::atomic<bool> polling{true};
  std::atomic<long> answers{0};
  std::thread poller([&] {
    httplib::Client c("127.0.0.1", http_port);
    c.set_read_timeout(30, 0);
    for (int i = 0; polling; ++i) {
      const auto s = c.Get("/status");
      const auto bt = c.Get("/map.bt");
      const auto q = c.Get("/occupancy?x=1.0&y=1.0&z=0.1");
      if (s && s->status == 200 && bt && bt->status == 200 && q && q->status == 200) ++answers;
      if (i % 10 == 0) c.Post("/save", R"({"prefix": "polled"})", "application/json");
      if (i % 7 == 0) c.Get("/map.pcd");
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });

  // The stream ends with its end-of-stream packet; a link that gave up gets 30 s more.
  bool done = false;
  for (int after_link = 0; !done && after_link < 30; after_link += link_done ? 1 : 0) done = mapper.wait_done(1.0);
  abort = !done;
  link_thread.join();
  polling = false;
  poller.join();
  http.stop();
  saver.stop_autosave();
  mapper.stop();
  ASSERT_TRUE(done);
  EXPECT_EQ(link.error, "");
  ASSERT_NO_THROW(saver.save(saver.default_prefix()));

  const MapperStatus s = mapper.status();
  ASSERT_TRUE(s.link);
  EXPECT_EQ(s.source_state, SourceState::Ended);
  EXPECT_EQ(link.connections, 2);
  EXPECT_EQ(s.link->disconnects, 1);
  EXPECT_EQ(s.link->reconnects, 1);
  EXPECT_EQ(s.link->rejected, link.corrupt_sent);  // every corrupt packet, and nothing else
  EXPECT_GE(link.corrupt_sent, 50);
  EXPECT_EQ(s.link->sweeps_without_pose, 0);
  EXPECT_EQ(s.received, link.sweeps_sent);  // every intact sweep arrived ...
  EXPECT_EQ(s.dropped, 0);                  // ... none was dropped (the queue holds the whole stream) ...
  EXPECT_EQ(s.processed, s.received);       // ... and every one was mapped
  EXPECT_EQ(s.mapping_errors, 0);
  EXPECT_GT(answers.load(), 10);
  EXPECT_GE(saver.status().autosaves, 1);
  const std::unique_ptr<RadarMap> saved = load_map_ot(config.out_prefix + ".ot", config.map);
  EXPECT_EQ(test::octree_difference(saved->tree(), map.unguarded().tree()), "");
  EXPECT_GT(saved->tree().size(), 100u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace omni
