#pragma once
// Progress of an offline run: a redrawn line on a terminal, plain periodic lines otherwise.

#include <cstdio>

namespace omni {

class ProgressLine {
 public:
  // Writes to `out` (normally stderr) at most every `interval_s` seconds of wall time.
  ProgressLine(std::FILE* out, double interval_s);

  // fraction in [0, 1] or negative when unknown; data_s = seconds of data consumed so far.
  void update(double fraction, double data_s, double elapsed_s, long detections);
  // Final line (always written).
  void done(double data_s, double elapsed_s, long detections);

 private:
  void print(double fraction, double data_s, double elapsed_s, long detections, bool final_line);

  std::FILE* out_;
  double interval_s_;
  bool tty_;
  double last_print_s_ = -1e9;
};

}  // namespace omni
