#pragma once
// Progress of an offline run: a bar redrawn in place on a terminal, plain periodic lines
// otherwise (CI logs). Each line shows the fraction done, the data rate (seconds of data per
// second of processing) and, when the fraction is known, the time left.

#include <cstdio>
#include <string>

namespace omni {

class ProgressLine {
 public:
  // Writes to `out` (normally stderr) at most every `interval_s` seconds of wall time; redraws
  // in place (at most every 0.2 s) when `out` is a terminal.
  ProgressLine(std::FILE* out, double interval_s);
  // Same with the terminal decision made by the caller (tests).
  ProgressLine(std::FILE* out, double interval_s, bool terminal);

  // fraction in [0, 1] or negative when unknown; data_s = seconds of data consumed so far;
  // mapped = detections mapped so far.
  void update(double fraction, double data_s, double elapsed_s, long mapped);
  // Final line (always written): the last fraction seen, totals and the mean rate.
  void done(double data_s, double elapsed_s, long mapped);

  // "1:02:03" for 3723 s, "2:05" for 125 s, "42 s" below a minute, "9.4 s" below ten seconds;
  // "?" when not finite.
  static std::string format_duration(double seconds);

 private:
  void print(const std::string& text);

  std::FILE* out_;
  double interval_s_;
  bool tty_;
  double last_print_s_ = 0.0;  // the first line waits one interval (no "0%" line at the start)
  double last_fraction_ = -1.0;
};

}  // namespace omni
