#include "h2vtol/engine/exec/progress.hpp"

#include <cmath>

namespace h2vtol {

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  char buf[64];
  const double s = std::round(seconds);
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  } else if (s < 3600) {
    const long total = static_cast<long>(s);
    std::snprintf(buf, sizeof buf, "%ld min %02ld s", total / 60, total % 60);
  } else {
    const double minutes = std::round(seconds / 60);
    if (minutes >= 1e12) return "more than a million years";
    const long long m = static_cast<long long>(minutes);
    std::snprintf(buf, sizeof buf, "%lld h %02lld min", m / 60, m % 60);
  }
  return buf;
}

std::string progress_line(uint64_t done, uint64_t total, double seconds) {
  const double rate = seconds > 0 ? static_cast<double>(done) / seconds : 0.0;
  const std::string eta =
      done >= total ? duration_text(0.0)
                    : rate > 0 ? duration_text(static_cast<double>(total - done) / rate) : "?";
  char buf[256];
  std::snprintf(buf, sizeof buf, "%llu/%llu samples (%.1f %%), %.3g samples/s, ETA %s",
                static_cast<unsigned long long>(done), static_cast<unsigned long long>(total),
                total ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0,
                rate, eta.c_str());
  return buf;
}

ProgressMeter::ProgressMeter(ProgressStyle style, uint64_t total, std::FILE* out)
    : style_(style), total_(total), out_(out) {}

void ProgressMeter::update(uint64_t done, double seconds) {
  switch (style_) {
    case ProgressStyle::none: return;
    case ProgressStyle::terminal:
      if (seconds - last_seconds_ > 0.2) print(done, seconds, false);
      return;
    case ProgressStyle::lines: {
      const double tenth = kProgressLineFraction * static_cast<double>(total_);
      bool due = seconds - (printed_ ? last_seconds_ : 0.0) >= kProgressLineSeconds;
      if (static_cast<double>(done) >= static_cast<double>(next_tenth_) * tenth) due = true;
      if (!due) return;
      while (next_tenth_ <= 10 && static_cast<double>(done) >= static_cast<double>(next_tenth_) * tenth) {
        ++next_tenth_;
      }
      print(done, seconds, false);
      return;
    }
  }
}

void ProgressMeter::finish(uint64_t done, double seconds) {
  if (style_ == ProgressStyle::none) return;
  if (style_ == ProgressStyle::lines && printed_ && last_done_ == done) return;
  print(done, seconds, true);
}

void ProgressMeter::print(uint64_t done, double seconds, bool final_line) {
  const std::string text = progress_line(done, total_, seconds);
  if (style_ == ProgressStyle::terminal) {
    const int width = 30;
    const int filled = total_ ? static_cast<int>(width * static_cast<double>(done) /
                                                 static_cast<double>(total_))
                              : width;
    std::string bar(static_cast<size_t>(filled), '#');
    bar.resize(width, ' ');
    std::string line = "[" + bar + "] " + text;
    // '\r' returns to the start of the line but erases nothing: a shorter line than the last
    // (ETA "9 s" after "10 s") would leave the old tail ("ETA 9 ss"). Blank it with spaces.
    if (line.size() < last_width_) line.append(last_width_ - line.size(), ' ');
    last_width_ = line.size();  // what the terminal shows now, blanks included
    std::fprintf(out_, "\r%s%s", line.c_str(), final_line ? "\n" : "");
  } else {
    std::fprintf(out_, "h2vtol run: %s\n", text.c_str());
  }
  std::fflush(out_);
  last_seconds_ = seconds;
  last_done_ = done;
  printed_ = true;
}

}  // namespace h2vtol
