#include "radar_io/link/streamer.hpp"

#include <chrono>
#include <stdexcept>
#include <thread>

#include "radar_io/core/pose_sample.hpp"
#include "radar_io/link/wire.hpp"

namespace omni {
namespace {

using Clock = std::chrono::steady_clock;

void note(const std::function<void(const std::string&)>& log, const std::string& line) {
  if (log) log(line);
}

}  // namespace

TcpStreamer::TcpStreamer(net::Socket listener, Source& source, StreamerOptions options)
    : listener_(std::move(listener)), source_(source), options_(std::move(options)) {
  if (!(options_.speed >= 0.0)) throw std::invalid_argument("streamer: speed must be >= 0");
}

bool TcpStreamer::wait_for_client(const std::atomic<bool>* stop, const std::function<void(const std::string&)>& log) {
  while (!(stop && stop->load())) {
    client_ = net::accept_tcp(listener_, 0.1);
    if (client_.valid()) {
      ++stats_.clients;
      note(log, "client connected (" + std::to_string(stats_.clients) + ")");
      return true;
    }
  }
  return false;
}

bool TcpStreamer::send_packet(const std::vector<std::uint8_t>& bytes,
                              const std::function<void(const std::string&)>& log) {
  std::string error;
  if (net::send_all(client_, bytes, options_.send_timeout_s, error)) {
    ++stats_.packets;
    return true;
  }
  client_.close();
  ++stats_.lost_clients;
  note(log, "client lost: " + error + "; waiting for the next one");
  return false;
}

bool TcpStreamer::send_frame(const Frame& frame, const std::function<void(const std::string&)>& log) {
  const PoseSample pose = pose_sample_of(frame.stamp_s, options_.frame_id, frame.T_world_base);
  if (!send_packet(wire::encode(pose, sequence_++), log)) return false;
  const wire::SweepPacket sweep{frame.stamp_s, frame.sensor_index, frame.profile};
  if (!send_packet(wire::encode(sweep, sequence_++), log)) return false;
  ++stats_.frames;
  return true;
}

void TcpStreamer::run(const std::atomic<bool>* stop, const std::function<void(const std::string&)>& log) {
  auto stopped = [&] { return stop && stop->load(); };
  std::optional<double> first_stamp_s;
  Clock::time_point t0;
  std::optional<Frame> frame = source_.next();
  while (frame && !stopped()) {
    if (!client_.valid()) {
      if (!wait_for_client(stop, log)) return;
      first_stamp_s.reset();  // restart the pacing: no burst after a pause
    }
    if (!first_stamp_s) first_stamp_s = frame->stamp_s, t0 = Clock::now();
    if (options_.speed > 0.0) {
      const auto due = t0 + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>((frame->stamp_s - *first_stamp_s) / options_.speed));
      while (!stopped() && Clock::now() < due)
        std::this_thread::sleep_until(std::min(due, Clock::now() + std::chrono::milliseconds(20)));
    }
    if (send_frame(*frame, log)) frame = source_.next();  // else resend it to the next client
  }
  while (!stopped()) {  // the end of the stream must reach a client
    if (!client_.valid() && !wait_for_client(stop, log)) return;
    if (send_packet(wire::encode(wire::EndOfStream{}, sequence_++), log)) break;
  }
  client_.shutdown();
  client_.close();
}

}  // namespace omni
