// The live pipeline: the frame queue, the meters, and the mapper, whose live map must equal the
// offline map of the same stream, and which drops whole frames, oldest first, when behind.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "octo_server/config/loader.hpp"
#include "octo_server/live/map.hpp"
#include "octo_server/live/mapper.hpp"
#include "octo_server/live/meters.hpp"
#include "octo_server/live/queue.hpp"
#include "octo_server/run/offline_run.hpp"
#include "octo_server/run/source_factory.hpp"
#include "support/octree_compare.hpp"

namespace omni {
namespace {

const std::string kRoot = OMNI_SOURCE_DIR;

QueuedFrame frame_at(double t) {
  QueuedFrame q;
  q.frame.stamp_s = t;
  return q;
}

TEST(FrameQueue, FullLivePushDropsTheOldestWholeFrame) {
  FrameQueue q(3);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(q.push(frame_at(i), true));
  EXPECT_EQ(q.dropped(), 2);
  EXPECT_EQ(q.depth(), 3u);
  EXPECT_EQ(q.high_water(), 3u);
  q.close();
  EXPECT_FALSE(q.push(frame_at(9), true));
  std::vector<double> got;
  while (auto f = q.pop()) got.push_back(f->frame.stamp_s);
  EXPECT_EQ(got, (std::vector<double>{2, 3, 4}));
}

TEST(FrameQueue, BlockingPushWaitsForRoom) {
  FrameQueue q(1);
  ASSERT_TRUE(q.push(frame_at(0), false));
  std::atomic<bool> pushed{false};
  std::thread producer([&] {
    q.push(frame_at(1), false);
    pushed = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  EXPECT_FALSE(pushed);
  EXPECT_EQ(q.pop()->frame.stamp_s, 0.0);
  producer.join();
  EXPECT_EQ(q.pop()->frame.stamp_s, 1.0);
  EXPECT_EQ(q.dropped(), 0);
  EXPECT_THROW(FrameQueue(0), std::invalid_argument);
}

QueuedFrame arriving_now(double t) {
  QueuedFrame q = frame_at(t);
  q.arrival = std::chrono::steady_clock::now();
  return q;
}

// Waits up to a generous 60 s for pred(); true once it holds.
template <class Pred>
bool eventually(Pred pred) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!pred() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return pred();
}

// An idle consumer waits for the batch or the hold, then drains the queue frame by frame. No
// upper bound on a wait: the batch wake is told from the hold by a hold far longer than any wait.
TEST(FrameQueue, IdleConsumerWakesForABatchOrAfterTheHold) {
  using namespace std::chrono;
  {
    FrameQueue q(64, 4, hours(1));
    std::atomic<int> taken{0};
    std::thread consumer([&] {
      while (q.pop()) ++taken;
    });
    q.push(arriving_now(0), true);
    q.push(arriving_now(1), true);
    std::this_thread::sleep_for(milliseconds(50));
    EXPECT_EQ(taken.load(), 0);  // 2 of 4, and the hour not over: still held
    q.push(arriving_now(2), true);
    q.push(arriving_now(3), true);  // the batch is complete: woken long before the hold
    EXPECT_TRUE(eventually([&] { return taken.load() == 4; }));
    q.close();
    consumer.join();
  }
  // A lone frame goes after the hold, never before it.
  FrameQueue q(64, 4, milliseconds(200));
  std::atomic<int> taken{0};
  std::thread consumer([&] {
    while (q.pop()) ++taken;
  });
  const auto t1 = steady_clock::now();
  q.push(arriving_now(4), true);
  EXPECT_TRUE(eventually([&] { return taken.load() == 1; }));
  EXPECT_GE(steady_clock::now() - t1, milliseconds(190));
  q.close();
  consumer.join();
  EXPECT_THROW(FrameQueue(4, 0), std::invalid_argument);
}

TEST(FrameQueue, CloseReleasesAHeldFrame) {
  FrameQueue q(8, 8, std::chrono::seconds(60));
  q.push(arriving_now(0), true);
  std::optional<QueuedFrame> got;
  std::thread consumer([&] { got = q.pop(); });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  q.close();
  consumer.join();
  ASSERT_TRUE(got);
  EXPECT_EQ(got->frame.stamp_s, 0.0);
  EXPECT_FALSE(q.pop());
}

TEST(LatencyWindow, NearestRankPercentilesOverTheRecentSamples) {
  LatencyWindow w(100);
  for (int i = 1; i <= 200; ++i) w.add(i * 1e-3);  // the window keeps 101..200 ms
  const LatencySummary s = w.summary();
  EXPECT_EQ(s.samples, 100);
  EXPECT_EQ(s.total, 200);
  EXPECT_NEAR(s.p50_ms, 150.0, 1e-9);
  EXPECT_NEAR(s.p95_ms, 195.0, 1e-9);
  EXPECT_NEAR(s.p99_ms, 199.0, 1e-9);
  EXPECT_NEAR(s.max_ms, 200.0, 1e-9);
  EXPECT_EQ(LatencyWindow(4).summary().p99_ms, 0.0);
}

TEST(RateMeter, CountsEventsOverItsWindow) {
  RateMeter r(2.0);
  const auto t0 = RateMeter::Clock::time_point{} + std::chrono::seconds(1000);
  for (int i = 0; i < 40; ++i) r.add(t0 + std::chrono::milliseconds(50 * i));  // 20 per second for 2 s
  EXPECT_NEAR(r.per_second(t0 + std::chrono::milliseconds(2000)), 20.0, 1.0);
  EXPECT_NEAR(r.per_second(t0 + std::chrono::milliseconds(10000)), 0.0, 1e-9);
}

// A live source over pre-rendered frames.
class MemorySource : public LiveSource {
 public:
  explicit MemorySource(std::vector<Frame> frames) : frames_(std::move(frames)) {}
  std::optional<Frame> next() override {
    if (stop_ || i_ >= frames_.size()) return std::nullopt;
    return frames_[i_++];
  }
  double data_seconds() const override { return 0.0; }
  std::string describe() const override { return "memory"; }
  void interrupt() override { stop_ = true; }
  LinkStatus link_status() const override { return {}; }

 private:
  std::vector<Frame> frames_;
  std::size_t i_ = 0;
  std::atomic<bool> stop_{false};
};

std::vector<Frame> sim_frames(const AppConfig& config, std::size_t n) {
  auto source = open_source(config.source_uri, config);
  std::vector<Frame> frames;
  while (frames.size() < n)
    if (auto f = source->next())
      frames.push_back(std::move(*f));
    else
      break;
  return frames;
}

TEST(LiveMapper, LiveMapEqualsTheOfflineMapOfTheSameStream) {
  const AppConfig config = load_config(kRoot + "/config/default.yaml", {});
  auto offline_source = open_source(config.source_uri, config);
  RadarMap offline(config.map);
  run_offline(config, *offline_source, offline, RunControls{});

  auto live_source = open_source(config.source_uri, config);
  LiveMap live(std::make_unique<RadarMap>(config.map));
  LiveMapper mapper(config, *live_source, live, false);
  mapper.start();
  ASSERT_TRUE(mapper.wait_done(600.0));
  mapper.stop();
  const MapperStatus s = mapper.status();
  EXPECT_EQ(s.source_state, SourceState::Ended);
  EXPECT_EQ(s.dropped, 0);
  EXPECT_EQ(s.processed, s.received);
  EXPECT_GT(s.latency.total, 1000);
  EXPECT_EQ(test::octree_difference(offline.tree(), live.unguarded().tree()), "");
  EXPECT_GT(offline.tree().size(), 100u);
}

TEST(LiveMapper, WhenMappingIsBlockedTheOldestFramesAreDroppedWhole) {
  AppConfig config = load_config(kRoot + "/config/default.yaml", {"live.queue_frames=4"});
  std::vector<Frame> frames = sim_frames(config, 60);
  const double last_stamp = frames.back().stamp_s;
  MemorySource source(std::move(frames));
  LiveMap live(std::make_unique<RadarMap>(config.map));
  LiveMapper mapper(config, source, live, false);
  // Hold the map's write lock until the source is exhausted: mapping cannot proceed.
  live.write([&](RadarMap&) {
    mapper.start();
    for (int i = 0; i < 1000 && mapper.status().received < 60; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  });
  ASSERT_TRUE(mapper.wait_done(60.0));
  const MapperStatus s = mapper.status();
  EXPECT_EQ(s.received, 60);
  EXPECT_EQ(s.processed + s.dropped, 60);
  EXPECT_GE(s.processed, 4);  // the 4 newest, plus the one popped before the lock
  EXPECT_LE(s.processed, 5);
  EXPECT_EQ(s.last_stamp_s, last_stamp);
  EXPECT_EQ(s.pipeline.frames, s.processed);
  EXPECT_EQ(s.queue_high_water, 4u);
}

TEST(LiveMapper, StopInterruptsALiveSourceAndFlushes) {
  const AppConfig config = load_config(kRoot + "/config/default.yaml", {});
  MemorySource source(sim_frames(config, 600));
  LiveMap live(std::make_unique<RadarMap>(config.map));
  LiveMapper mapper(config, source, live, true);  // realtime: 10 ms per frame, 6 s in all
  mapper.start();
  ASSERT_TRUE(eventually([&] { return mapper.status().received >= 1; }));
  mapper.stop();
  const MapperStatus s = mapper.status();
  EXPECT_TRUE(s.mapping_done);
  EXPECT_EQ(s.processed, s.received);
  EXPECT_GE(s.received, 1);
  EXPECT_LT(s.received, 600);
  EXPECT_EQ(s.source_state, SourceState::Stopped);
}

}  // namespace
}  // namespace omni
