#include "radar_io/usb/stream.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "radar_io/usb/protocol.hpp"

namespace omni::usb {

int strip_ftdi_status(std::span<const std::uint8_t> transfer, std::vector<std::uint8_t>& out,
                      std::size_t packet_bytes) {
  if (packet_bytes <= kStatusBytes) throw std::invalid_argument("packet size must exceed the status bytes");
  int malformed = 0;
  for (std::size_t at = 0; at < transfer.size(); at += packet_bytes) {
    const std::size_t len = std::min(packet_bytes, transfer.size() - at);
    if (len < kStatusBytes) {
      ++malformed;
      continue;
    }
    out.insert(out.end(), transfer.begin() + static_cast<std::ptrdiff_t>(at + kStatusBytes),
               transfer.begin() + static_cast<std::ptrdiff_t>(at + len));
  }
  return malformed;
}

SweepAssembler::SweepAssembler(std::size_t sweep_bytes, int n_sweeps)
    : sweep_bytes_(sweep_bytes),
      n_sweeps_(n_sweeps),
      nominal_frame_bytes_(kSweepHeaderBytes + 4 * ((sweep_bytes + 3) / 4)) {
  if (sweep_bytes == 0 || n_sweeps < 1)
    throw std::invalid_argument("SweepAssembler: needs sweep_bytes > 0 and n_sweeps >= 1");
}

bool SweepAssembler::valid_length(std::uint32_t words) const {
  const std::size_t bytes = 4 * static_cast<std::size_t>(words);
  return bytes >= sweep_bytes_ && bytes <= 2 * sweep_bytes_ + 4;
}

void SweepAssembler::feed(std::span<const std::uint8_t> fifo_bytes) {
  buf_.insert(buf_.end(), fifo_bytes.begin(), fifo_bytes.end());
  while (step()) {
  }
  if (pos_ > 0 && pos_ * 2 >= buf_.size()) {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos_));
    pos_ = 0;
  }
}

bool SweepAssembler::step() {
  switch (state_) {
    case State::Header: {
      if (available() < kSweepHeaderBytes) return false;
      const std::span<const std::uint8_t> b(buf_.data() + pos_, kSweepHeaderBytes);
      const std::uint32_t words = load_le32(b, 4);
      if (load_le32(b, 0) != kSweepToken || !valid_length(words)) {
        ++stats_.corrupt_headers;
        start_scan();
        return true;
      }
      pos_ += kSweepHeaderBytes;
      need_data_ = sweep_bytes_;
      need_discard_ = 4 * static_cast<std::size_t>(words) - sweep_bytes_;
      current_.clear();
      current_.reserve(sweep_bytes_);
      state_ = State::Data;
      return true;
    }
    case State::Data: {
      if (available() == 0) return false;
      const std::size_t take = std::min(need_data_, available());
      current_.insert(current_.end(), buf_.begin() + static_cast<std::ptrdiff_t>(pos_),
                      buf_.begin() + static_cast<std::ptrdiff_t>(pos_ + take));
      pos_ += take;
      need_data_ -= take;
      const std::size_t drop = std::min(need_discard_, available());
      pos_ += drop;
      need_discard_ -= drop;
      if (need_data_ == 0 && need_discard_ == 0) finish_sweep();
      return true;
    }
    case State::Scan:
      return scan();
    case State::Done:
      trailing_bytes_ += available();
      pos_ = buf_.size();
      return false;
  }
  return false;
}

void SweepAssembler::start_scan() {
  lost_index_ = index_;
  pos_ += 1;  // the header may start one byte later (a dropped byte shifts the stream)
  scan_distance_ = 1;
  stats_.skipped_bytes += 1;
  state_ = State::Scan;
}

bool SweepAssembler::scan() {
  // A header further than (remaining - 1/2) frames away would round to an index past the end.
  const std::size_t budget = static_cast<std::size_t>(2 * (n_sweeps_ - lost_index_) - 1) * nominal_frame_bytes_ / 2;
  while (available() >= kSweepHeaderBytes && scan_distance_ < budget) {
    const std::span<const std::uint8_t> b(buf_.data() + pos_, kSweepHeaderBytes);
    if (load_le32(b, 0) == kSweepToken && valid_length(load_le32(b, 4))) {
      const double frames = static_cast<double>(scan_distance_) / static_cast<double>(nominal_frame_bytes_);
      const int found = lost_index_ + std::max(1, static_cast<int>(std::lround(frames)));
      if (found >= n_sweeps_) break;  // a token inside trailing bytes: nothing left to find
      stats_.lost_sweeps += found - lost_index_;
      ++stats_.resyncs;
      index_ = found;
      state_ = State::Header;
      return true;
    }
    ++pos_;
    ++scan_distance_;
    ++stats_.skipped_bytes;
  }
  if (available() >= kSweepHeaderBytes) {  // budget exhausted: the rest of the acquisition is gone
    stats_.lost_sweeps += n_sweeps_ - lost_index_;
    state_ = State::Done;
    return true;
  }
  return false;
}

void SweepAssembler::finish_sweep() {
  ready_.push_back({index_, std::move(current_)});
  current_ = {};
  ++stats_.sweeps;
  ++index_;
  state_ = index_ >= n_sweeps_ ? State::Done : State::Header;
}

std::vector<AssembledSweep> SweepAssembler::take() {
  return std::exchange(ready_, {});
}

void SweepAssembler::abort() {
  if (state_ == State::Done) return;
  stats_.lost_sweeps += n_sweeps_ - (state_ == State::Scan ? lost_index_ : index_);
  state_ = State::Done;
}

}  // namespace omni::usb
