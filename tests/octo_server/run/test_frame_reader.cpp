// Offline runs on two threads (offline.threads, octo_server/run/frame_reader.hpp): the frames come
// out in order, the queue stays bounded, a source's error surfaces after every frame before it,
// stopping joins a blocked reader, and a shipped scene and a recorded bag give the same map
// bytes with one and two threads, progress lines included.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "octo_server/config/loader.hpp"
#include "octo_server/run/frame_reader.hpp"
#include "octo_server/run/offline_run.hpp"
#include "octo_server/run/source_factory.hpp"
#include "radar_io/bag/source.hpp"
#include "radar_io/bag/writer.hpp"
#include "sim/source.hpp"

namespace omni {
namespace {

namespace fs = std::filesystem;

// n frames stamped 0, 1, 2, ... then the end, or an error naming a byte offset when `fail`.
class CountingSource : public Source {
 public:
  CountingSource(long n, bool fail) : n_(n), fail_(fail) {}
  std::optional<Frame> next() override {
    const long i = calls_++;
    if (i >= n_) {
      if (fail_) throw std::runtime_error("test.bag: bad record header at byte 4242");
      return std::nullopt;
    }
    Frame f;
    f.stamp_s = static_cast<double>(i);
    last_ = f.stamp_s;
    return f;
  }
  double progress() const override { return n_ > 0 ? last_ / static_cast<double>(n_) : 1.0; }
  double data_seconds() const override { return last_; }
  std::string describe() const override { return "counting"; }
  long calls() const { return calls_; }

 private:
  long n_;
  bool fail_;
  std::atomic<long> calls_{0};
  double last_ = 0.0;
};

TEST(FrameReader, FramesComeOutInOrderWithTheirProgress) {
  for (int threads : {1, 2}) {
    CountingSource source(500, false);
    FrameReader reader(source, threads, 8);
    long k = 0;
    while (const std::optional<ReadFrame> item = reader.next()) {
      EXPECT_EQ(item->frame.stamp_s, static_cast<double>(k)) << threads;
      EXPECT_EQ(item->data_seconds, static_cast<double>(k));
      EXPECT_DOUBLE_EQ(item->progress, static_cast<double>(k) / 500.0);
      ++k;
    }
    EXPECT_EQ(k, 500) << threads;
    EXPECT_FALSE(reader.next());
  }
}

TEST(FrameReader, ReadsAtMostTheQueueAhead) {
  CountingSource source(2000, false);
  FrameReader reader(source, 2, 4);
  long taken = 0;
  while (reader.next()) {
    ++taken;
    // Taken + queued (<= 4) + the one the reader holds while it waits for room.
    EXPECT_LE(source.calls(), taken + 4 + 1);
  }
  EXPECT_EQ(taken, 2000);
}

TEST(FrameReader, ASourceErrorComesAfterEveryFrameBeforeIt) {
  for (int threads : {1, 2}) {
    CountingSource source(37, true);
    FrameReader reader(source, threads, 4);
    long k = 0;
    try {
      while (reader.next()) ++k;
      ADD_FAILURE() << "no error, threads " << threads;
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "test.bag: bad record header at byte 4242");
    }
    EXPECT_EQ(k, 37) << threads;
  }
}

TEST(FrameReader, StoppingJoinsAReaderWaitingForRoom) {
  CountingSource source(1L << 40, false);
  auto reader = std::make_unique<FrameReader>(source, 2, 2);
  ASSERT_TRUE(reader->next());
  // The reader fills its queue of 2 and waits for room with a third frame in hand.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (source.calls() < 4 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_EQ(source.calls(), 4);
  reader->stop();
  EXPECT_FALSE(reader->next());
  reader.reset();  // joins (already joined): returns
  EXPECT_EQ(source.calls(), 4);
}

TEST(FrameReader, RejectsOtherThreadCounts) {
  CountingSource source(1, false);
  EXPECT_THROW(FrameReader(source, 3), std::invalid_argument);
}

std::string bt_bytes(RadarMap& map) {
  map.prune();
  std::ostringstream out;
  EXPECT_TRUE(map.tree().writeBinaryConst(out));
  return out.str();
}

// Maps `source` with offline.threads = threads (a progress line into a temp file), returns the
// .bt bytes and the mapped count; the progress file's text into *progress.
std::string map_with(const AppConfig& base, Source& source, int threads, long& mapped, std::string* progress) {
  AppConfig config = base;
  config.offline.threads = threads;
  RadarMap map(config.map);
  std::FILE* file = std::tmpfile();
  ProgressLine line(file, 1e-6, false);
  RunControls controls;
  controls.progress = &line;
  const RunResult r = run_offline(config, source, map, controls);
  mapped = r.report["counts"]["mapped"].get<long>();
  std::rewind(file);
  std::string text;
  for (int c; (c = std::fgetc(file)) != EOF;) text += static_cast<char>(c);
  std::fclose(file);
  if (progress) *progress = text;
  return bt_bytes(map);
}

TEST(OfflineThreads, ShippedSceneGivesTheSameMapBytesOnOneAndTwoThreads) {
  const AppConfig config = load_config(OMNI_SOURCE_DIR "/config/default.yaml", {});
  EXPECT_EQ(config.offline.threads, 2);  // the default
  long mapped1 = 0, mapped2 = 0;
  std::string progress;
  auto one = open_source(config.source_uri, config);
  const std::string bytes1 = map_with(config, *one, 1, mapped1, nullptr);
  auto two = open_source(config.source_uri, config);
  const std::string bytes2 = map_with(config, *two, 2, mapped2, &progress);
  EXPECT_GT(mapped1, 100);
  EXPECT_EQ(mapped1, mapped2);
  EXPECT_GT(bytes1.size(), 1000u);
  EXPECT_TRUE(bytes1 == bytes2) << "the maps differ (" << bytes1.size() << " vs " << bytes2.size() << " bytes)";
  // The progress line kept its fractions and rate on two threads.
  EXPECT_NE(progress.find("%"), std::string::npos) << progress;
  EXPECT_NE(progress.find("done"), std::string::npos) << progress;
}

TEST(OfflineThreads, RecordedBagGivesTheSameMapBytesOnOneAndTwoThreads) {
  // The raw-level simulator recorded as a bag (1 ms sweeps every 20 ms: small), then mapped.
  const AppConfig config = load_config(OMNI_SOURCE_DIR "/config/default.yaml",
                                       {"sim.level=raw", "radar.t_sweep_s=0.001", "sim.sweep_period_s=0.02"});
  const std::string bag =
      (fs::temp_directory_path() / ("offline_threads_" + std::to_string(::getpid()) + ".bag")).string();
  {
    SimSource sim(load_scene(config.source_uri.substr(4)), config.radar, config.mount, config.sim, config.range_fft);
    BagWriter writer(bag, config.bag);
    ASSERT_TRUE(sim.attach_recorder(&writer));
    while (sim.next()) {
    }
    writer.close();
  }
  long mapped1 = 0, mapped2 = 0;
  BagSource one(bag, config.bag, config.radar, config.range_fft, config.mount);
  const std::string bytes1 = map_with(config, one, 1, mapped1, nullptr);
  BagSource two(bag, config.bag, config.radar, config.range_fft, config.mount);
  const std::string bytes2 = map_with(config, two, 2, mapped2, nullptr);
  fs::remove(bag);
  EXPECT_GT(mapped1, 100);
  EXPECT_EQ(mapped1, mapped2);
  EXPECT_TRUE(bytes1 == bytes2) << "the maps differ (" << bytes1.size() << " vs " << bytes2.size() << " bytes)";
}

}  // namespace
}  // namespace omni
