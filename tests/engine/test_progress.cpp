// h2vtol run --progress: the ETA's duration text, the progress line and when the meter prints.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <string>

#include "h2vtol/engine/exec/progress.hpp"

namespace h2vtol {
namespace {

TEST(Progress, DurationTextByUnit) {
  EXPECT_EQ(duration_text(0.0), "0 s");
  EXPECT_EQ(duration_text(0.4), "0 s");
  EXPECT_EQ(duration_text(12.0), "12 s");
  EXPECT_EQ(duration_text(59.4), "59 s");
  EXPECT_EQ(duration_text(59.6), "1 min 00 s");      // rounds up into the next unit
  EXPECT_EQ(duration_text(185.0), "3 min 05 s");     // 3 x 60 + 5
  EXPECT_EQ(duration_text(3599.6), "1 h 00 min");
  EXPECT_EQ(duration_text(3720.0), "1 h 02 min");    // 62 min
  EXPECT_EQ(duration_text(100 * 3600.0 + 59 * 60), "100 h 59 min");
  EXPECT_EQ(duration_text(-1.0), "?");
  EXPECT_EQ(duration_text(std::numeric_limits<double>::infinity()), "?");
  // The old glitch: no unit is ever doubled ("0 ss").
  for (double s : {0.0, 9.0, 10.0, 60.0, 3600.0}) {
    EXPECT_EQ(duration_text(s).find("ss"), std::string::npos) << s;
  }
}

TEST(Progress, LineHasDoneRateAndEta) {
  // 1200 of 10000 in 2 s: 600 samples/s; 8800 left / 600 = 14.7 s -> "15 s".
  EXPECT_EQ(progress_line(1200, 10000, 2.0),
            "1200/10000 samples (12.0 %), 600 samples/s, ETA 15 s");
  EXPECT_EQ(progress_line(0, 10, 0.0), "0/10 samples (0.0 %), 0 samples/s, ETA ?");
  EXPECT_EQ(progress_line(10, 10, 5.0), "10/10 samples (100.0 %), 2 samples/s, ETA 0 s");
}

std::string read_all(std::FILE* f) {
  std::rewind(f);
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  return out;
}

int lines_of(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

TEST(Progress, LinesEveryTenthOrThirtySeconds) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ProgressMeter m(ProgressStyle::lines, 100, f);
  m.update(5, 1.0);    // below the first tenth, 1 s: nothing
  m.update(10, 2.0);   // the first tenth: a line
  m.update(15, 3.0);   // nothing
  m.update(16, 32.5);  // 30.5 s since the last line: a line
  m.update(35, 33.0);  // past the second and third tenths at once: one line
  m.update(36, 34.0);  // nothing
  m.update(100, 40.0); // a line
  m.finish(100, 40.0); // the same count: no second line
  const std::string out = read_all(f);
  std::fclose(f);
  EXPECT_EQ(lines_of(out), 4) << out;
  EXPECT_NE(out.find("h2vtol run: 10/100 samples (10.0 %), 5 samples/s, ETA 18 s\n"),
            std::string::npos) << out;
  EXPECT_NE(out.find("16/100 samples"), std::string::npos) << out;
  EXPECT_EQ(out.find('\r'), std::string::npos) << out;  // no terminal control in a file
}

TEST(Progress, TerminalBlanksTheTailOfALongerLine) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ProgressMeter m(ProgressStyle::terminal, 1000, f);
  m.update(1, 10.0);      // ETA 9990 s: "2 h 47 min"
  m.update(999, 11.0);    // ETA 0 s: a shorter line
  m.finish(1000, 11.0);
  const std::string out = read_all(f);
  std::fclose(f);
  // Every redraw is at least as long as the one before it, so no old character survives.
  size_t previous = 0;
  size_t at = 0;
  while ((at = out.find('\r', at)) != std::string::npos) {
    const size_t end = out.find_first_of("\r\n", at + 1);
    const size_t len = (end == std::string::npos ? out.size() : end) - at - 1;
    EXPECT_GE(len, previous);
    previous = len;
    ++at;
  }
  EXPECT_EQ(out.back(), '\n');
}

TEST(Progress, NoneWritesNothing) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ProgressMeter m(ProgressStyle::none, 10, f);
  m.update(10, 100.0);
  m.finish(10, 100.0);
  EXPECT_EQ(read_all(f), "");
  std::fclose(f);
}

}  // namespace
}  // namespace h2vtol
