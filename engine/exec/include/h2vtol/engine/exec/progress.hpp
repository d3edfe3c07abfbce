#pragma once
// The progress of a run on stderr (h2vtol run --progress): on a terminal a live bar redrawn in
// place; elsewhere (a pipe, a file: --progress always) a line every 10 % of the samples or every
// 30 s, whichever comes first, each with the samples done, the rate and the ETA.
#include <cstdint>
#include <cstdio>
#include <string>

namespace h2vtol {

enum class ProgressStyle {
  none,      // nothing
  terminal,  // one line redrawn with '\r'
  lines,     // a new line every kProgressLineFraction of the samples or kProgressLineSeconds
};

inline constexpr double kProgressLineFraction = 0.1;
inline constexpr double kProgressLineSeconds = 30.0;

// A duration for people: "12 s", "3 min 05 s", "1 h 02 min" (rounded to the unit shown; a
// negative or non-finite duration is "?").
std::string duration_text(double seconds);

// "1200/10000 samples (12.0 %), 3.45e+03 samples/s, ETA 2 s" (the ETA from the rate so far;
// "ETA ?" before any sample).
std::string progress_line(uint64_t done, uint64_t total, double seconds);

class ProgressMeter {
 public:
  ProgressMeter(ProgressStyle style, uint64_t total, std::FILE* out = stderr);
  // `done` of the total after `seconds`: prints when it is due (terminal: every 0.2 s; lines:
  // when a next tenth is reached or 30 s have passed since the last line).
  void update(uint64_t done, double seconds);
  // The last line (terminal: ends the bar's line; lines: a final line unless one was just
  // printed for the same count).
  void finish(uint64_t done, double seconds);

 private:
  void print(uint64_t done, double seconds, bool final_line);

  ProgressStyle style_;
  uint64_t total_;
  std::FILE* out_;
  double last_seconds_ = -1.0;
  uint64_t last_done_ = 0;
  bool printed_ = false;
  uint64_t next_tenth_ = 1;  // lines: the next multiple of total/10 that prints
  size_t last_width_ = 0;    // terminal: the previous line's length, blanked by a shorter one
};

}  // namespace h2vtol
