// The progress line: rate and time left, redrawn in place on a terminal, plain lines otherwise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "octo_server/run/progress.hpp"

namespace omni {
namespace {

// Everything written to a temporary file by `body`.
template <typename F>
std::string capture(F body) {
  std::FILE* f = std::tmpfile();
  body(f);
  std::fflush(f);
  std::rewind(f);
  std::string out;
  for (int c; (c = std::fgetc(f)) != EOF;) out += static_cast<char>(c);
  std::fclose(f);
  return out;
}

TEST(ProgressLine, PlainPeriodicLinesWithRateAndTimeLeft) {
  const std::string out = capture([](std::FILE* f) {
    ProgressLine p(f, 1.0, false);
    p.update(0.25, 10.0, 2.0, 7);  // printed
    p.update(0.30, 12.0, 2.5, 8);  // within the interval: not printed
    p.update(0.50, 20.0, 4.0, 9);  // printed
    p.done(40.0, 8.0, 12);
  });
  EXPECT_EQ(out.find('\r'), std::string::npos);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 3);
  EXPECT_NE(out.find(" 25% | 10.0 s of data | 5.0x real time | 7 mapped | 6.0 s left\n"), std::string::npos) << out;
  EXPECT_NE(out.find(" 50% | 20.0 s of data | 5.0x real time | 9 mapped | 4.0 s left\n"), std::string::npos) << out;
  EXPECT_EQ(out.find("12.0 s of data"), std::string::npos);
  EXPECT_NE(out.find("done: 50% | 40.0 s of data in 8.0 s | 5.0x real time | 12 mapped\n"), std::string::npos) << out;
}

TEST(ProgressLine, TerminalRedrawsInPlaceAndErasesTheRest) {
  const std::string out = capture([](std::FILE* f) {
    ProgressLine p(f, 5.0, true);  // a terminal redraws every 0.2 s at most
    p.update(0.1, 1.0, 1.0, 0);
    p.update(0.2, 2.0, 1.3, 0);
    p.done(2.0, 1.4, 0);
  });
  EXPECT_EQ(std::count(out.begin(), out.end(), '\r'), 3);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1);
  EXPECT_NE(out.find("\033[K"), std::string::npos);
  EXPECT_NE(out.find("[#### "), std::string::npos) << out;
}

TEST(ProgressLine, UnknownLengthShowsElapsedInsteadOfTimeLeft) {
  const std::string out = capture([](std::FILE* f) {
    ProgressLine p(f, 0.0, false);
    p.update(-1.0, 30.0, 75.0, 3);
  });
  EXPECT_NE(out.find("30.0 s of data | 0.4x real time | 3 mapped | elapsed 1:15"), std::string::npos) << out;
  EXPECT_EQ(out.find("left"), std::string::npos);
}

TEST(ProgressLine, Durations) {
  EXPECT_EQ(ProgressLine::format_duration(9.4), "9.4 s");
  EXPECT_EQ(ProgressLine::format_duration(42.4), "42 s");
  EXPECT_EQ(ProgressLine::format_duration(125.0), "2:05");
  EXPECT_EQ(ProgressLine::format_duration(3723.0), "1:02:03");
  EXPECT_EQ(ProgressLine::format_duration(std::nan("")), "?");
}

}  // namespace
}  // namespace omni
