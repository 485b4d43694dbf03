// A one-line progress report on stderr for long runs: on a terminal a bar redrawn in
// place (done/total, rate, ETA) at most ten times a second; otherwise nothing, or with
// `plain_lines` one line at every tenth of the work (so logs and pipes stay readable).
#pragma once

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

#include <unistd.h>

namespace holistic::cli {

class Progress {
 public:
  Progress(std::string what, int total, bool plain_lines = false)
      : what_(std::move(what)), total_(total), tty_(isatty(fileno(stderr)) != 0), plain_(plain_lines),
        start_(std::chrono::steady_clock::now()) {}
  ~Progress() { finish(); }

  // Safe to call from several threads.
  void update(int done) {
    if (!tty_ && !plain_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - start_).count();
    const double rate = s > 0 ? done / s : 0;
    char tail[96];
    if (done < total_ && rate > 0)
      std::snprintf(tail, sizeof tail, "%.1f/s, ETA %.0f s", rate, (total_ - done) / rate);
    else
      std::snprintf(tail, sizeof tail, "%.1f/s, %.1f s", rate, s);
    if (!tty_) {
      const int step = (10 * done) / (total_ > 0 ? total_ : 1);
      if (step <= last_step_ && done < total_) return;
      if (done == total_ && last_step_ >= 10) return;
      last_step_ = step;
      std::fprintf(stderr, "%s: %d/%d (%s)\n", what_.c_str(), done, total_, tail);
      return;
    }
    if (done < total_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    constexpr int kWidth = 24;
    const int filled = total_ > 0 ? kWidth * done / total_ : kWidth;
    std::string bar(filled, '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r%s [%s] %d/%d  %s   ", what_.c_str(), bar.c_str(), done, total_, tail);
    std::fflush(stderr);
    drawn_ = true;
  }
  // Prints a line (e.g. a failure) without breaking the bar.
  void message(const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (tty_ && drawn_) std::fprintf(stderr, "\r%*s\r", static_cast<int>(what_.size()) + 72, "");
    std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
  }
  void finish() {
    if (!tty_ || !drawn_) return;
    std::fprintf(stderr, "\r%*s\r", static_cast<int>(what_.size()) + 72, "");
    std::fflush(stderr);
    drawn_ = false;
  }

 private:
  std::string what_;
  int total_;
  bool tty_, plain_;
  bool drawn_ = false;
  int last_step_ = -1;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_, last_{};
};

}  // namespace holistic::cli
