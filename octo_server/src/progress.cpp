#include "octo_server/progress.hpp"

#include <unistd.h>

#include <algorithm>

namespace omni {

ProgressLine::ProgressLine(std::FILE* out, double interval_s)
    : out_(out), interval_s_(interval_s), tty_(isatty(fileno(out)) == 1) {
  if (tty_) interval_s_ = std::min(interval_s_, 0.2);  // a terminal line can be redrawn often
}

void ProgressLine::update(double fraction, double data_s, double elapsed_s, long detections) {
  if (elapsed_s - last_print_s_ < interval_s_) return;
  last_print_s_ = elapsed_s;
  print(fraction, data_s, elapsed_s, detections, false);
}

void ProgressLine::done(double data_s, double elapsed_s, long detections) {
  print(1.0, data_s, elapsed_s, detections, true);
}

void ProgressLine::print(double fraction, double data_s, double elapsed_s, long detections, bool final_line) {
  const double speed = elapsed_s > 0.0 ? data_s / elapsed_s : 0.0;
  char bar[23] = "[                    ]";
  if (fraction >= 0.0) {
    const int filled = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 20.0);
    for (int i = 0; i < filled; ++i) bar[1 + i] = '#';
  }
  const double eta_s = fraction > 0.0 ? elapsed_s * (1.0 - fraction) / fraction : 0.0;
  if (tty_) std::fputc('\r', out_);
  if (fraction >= 0.0) {
    std::fprintf(out_, "%s %3.0f%% | %.1f s of data | %.1fx real time | %ld detections | %.1f s left",
                 bar, 100.0 * fraction, data_s, speed, detections, final_line ? 0.0 : eta_s);
  } else {
    std::fprintf(out_, "%.1f s of data | %.1fx real time | %ld detections", data_s, speed, detections);
  }
  if (!tty_ || final_line) std::fputc('\n', out_);
  std::fflush(out_);
}

}  // namespace omni
