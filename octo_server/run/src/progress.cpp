#include "octo_server/run/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace omni {

namespace {

constexpr int kBarWidth = 24;

std::string bar_of(double fraction) {
  const int filled = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * kBarWidth);
  std::string bar(kBarWidth + 2, ' ');
  bar.front() = '[';
  bar.back() = ']';
  std::fill_n(bar.begin() + 1, filled, '#');
  return bar;
}

std::string rate_of(double data_s, double elapsed_s) {
  char buf[64];
  if (elapsed_s > 0.0)
    std::snprintf(buf, sizeof buf, "%.1fx real time", data_s / elapsed_s);
  else
    std::snprintf(buf, sizeof buf, "-x real time");
  return buf;
}

}  // namespace

ProgressLine::ProgressLine(std::FILE* out, double interval_s)
    : ProgressLine(out, interval_s, isatty(fileno(out)) == 1) {}

ProgressLine::ProgressLine(std::FILE* out, double interval_s, bool terminal)
    : out_(out), interval_s_(interval_s), tty_(terminal) {
  if (tty_) interval_s_ = std::min(interval_s_, 0.2);  // a terminal line can be redrawn often
}

std::string ProgressLine::format_duration(double seconds) {
  if (!std::isfinite(seconds)) return "?";
  const long s = std::lround(std::max(seconds, 0.0));
  char buf[48];
  if (seconds < 9.95)
    std::snprintf(buf, sizeof buf, "%.1f s", std::max(seconds, 0.0));
  else if (s < 60)
    std::snprintf(buf, sizeof buf, "%ld s", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

void ProgressLine::update(double fraction, double data_s, double elapsed_s, long mapped) {
  last_fraction_ = fraction;
  if (elapsed_s - last_print_s_ < interval_s_) return;
  last_print_s_ = elapsed_s;
  char buf[256];
  if (fraction >= 0.0) {
    // Time left at the mean rate so far; unknown until some progress was made.
    const double left_s = fraction > 0.0 ? elapsed_s * (1.0 - fraction) / fraction : NAN;
    std::snprintf(buf, sizeof buf, "%s %3.0f%% | %.1f s of data | %s | %ld mapped | %s left", bar_of(fraction).c_str(),
                  100.0 * std::clamp(fraction, 0.0, 1.0), data_s, rate_of(data_s, elapsed_s).c_str(), mapped,
                  format_duration(left_s).c_str());
  } else {
    std::snprintf(buf, sizeof buf, "%.1f s of data | %s | %ld mapped | elapsed %s", data_s,
                  rate_of(data_s, elapsed_s).c_str(), mapped, format_duration(elapsed_s).c_str());
  }
  print(buf);
}

void ProgressLine::done(double data_s, double elapsed_s, long mapped) {
  char buf[256];
  const std::string reached =
      last_fraction_ >= 0.0 ? std::to_string(std::lround(100.0 * std::clamp(last_fraction_, 0.0, 1.0))) + "% | " : "";
  std::snprintf(buf, sizeof buf, "done: %s%.1f s of data in %s | %s | %ld mapped", reached.c_str(), data_s,
                format_duration(elapsed_s).c_str(), rate_of(data_s, elapsed_s).c_str(), mapped);
  print(buf);
  if (tty_) std::fputc('\n', out_);
  std::fflush(out_);
}

void ProgressLine::print(const std::string& text) {
  if (tty_) {
    // Return to the line start, draw, erase what a longer previous line left behind.
    std::fprintf(out_, "\r%s\033[K", text.c_str());
  } else {
    std::fprintf(out_, "%s\n", text.c_str());
  }
  std::fflush(out_);
}

}  // namespace omni
