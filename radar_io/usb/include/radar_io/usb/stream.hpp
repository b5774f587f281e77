#pragma once
// The kit's sweep stream as pure functions: FTDI packet stripping and sweep framing with
// resynchronisation (doc "Acquisition"). Bulk IN transfers arrive as 512-byte packets, each
// starting with two modem-status bytes; what remains is the FIFO byte stream of the kit: per
// sweep an 8-byte header `80 00 00 00`, L (words), then 4 L bytes of which the first B are data.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace omni::usb {

// Appends the FIFO bytes of one bulk IN transfer (packets of `packet_bytes`, the last one may be
// short) to `out`, dropping the two status bytes that start every packet. Returns the number of
// malformed packets (a trailing packet shorter than its status bytes), which carry no data.
int strip_ftdi_status(std::span<const std::uint8_t> transfer, std::vector<std::uint8_t>& out,
                      std::size_t packet_bytes = 512);

// One complete sweep: its index in the acquisition (0 .. n-1) and its B data bytes.
struct AssembledSweep {
  int index = 0;
  std::vector<std::uint8_t> data;
};

struct SweepFrameStats {
  long sweeps = 0;           // complete sweeps delivered
  long corrupt_headers = 0;  // a header without the 80 00 00 00 token, or with 4 L < B or 4 L > 2 B + 4
  long resyncs = 0;          // headers found again by scanning after a corrupt one
  long lost_sweeps = 0;      // sweeps of the acquisition never delivered (corrupt, cut off, aborted)
  long skipped_bytes = 0;    // bytes discarded while scanning for a header
};

// Splits the FIFO stream of one acquisition of `n_sweeps` sweeps into sweeps. After a corrupt
// header it scans byte by byte for the next valid header; the sweep index of the header found is
// estimated from the distance travelled in nominal frames (8 + 4 ceil(B / 4) bytes), so sweeps
// after a glitch keep their place in time. Gives up (the rest counts as lost) once a header
// found further on would round to an index past the acquisition's last sweep.
class SweepAssembler {
 public:
  // Throws std::invalid_argument for sweep_bytes == 0 or n_sweeps < 1.
  SweepAssembler(std::size_t sweep_bytes, int n_sweeps);

  // Consumes FIFO bytes (status bytes already stripped).
  void feed(std::span<const std::uint8_t> fifo_bytes);
  // The sweeps completed since the last call, in index order.
  std::vector<AssembledSweep> take();
  // Every sweep has been delivered or given up.
  bool complete() const { return state_ == State::Done; }
  // The stream stopped early (timeout, aborted transfer): what is unfinished counts as lost.
  void abort();

  const SweepFrameStats& stats() const { return stats_; }
  // Bytes that arrived after the acquisition was complete (discarded).
  std::size_t trailing_bytes() const { return trailing_bytes_; }

 private:
  enum class State { Header, Data, Scan, Done };
  bool valid_length(std::uint32_t words) const;
  std::size_t available() const { return buf_.size() - pos_; }
  bool step();  // processes what it can; false when it needs more bytes
  void start_scan();
  bool scan();
  void finish_sweep();

  std::size_t sweep_bytes_;
  int n_sweeps_;
  std::size_t nominal_frame_bytes_;
  State state_ = State::Header;
  int index_ = 0;  // sweep expected next / being read
  std::size_t need_data_ = 0, need_discard_ = 0;
  std::vector<std::uint8_t> current_;
  int lost_index_ = 0;             // first sweep lost to a corrupt header
  std::size_t scan_distance_ = 0;  // bytes from that sweep's header start to pos_
  std::vector<std::uint8_t> buf_;
  std::size_t pos_ = 0;
  std::vector<AssembledSweep> ready_;
  SweepFrameStats stats_;
  std::size_t trailing_bytes_ = 0;
};

}  // namespace omni::usb
