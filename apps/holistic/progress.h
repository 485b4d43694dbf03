// A one-line progress report on stderr for long runs, drawn only when stderr is a
// terminal (so logs and pipes stay clean), at most ten times a second.
#pragma once

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

#include <unistd.h>

namespace holistic::cli {

class Progress {
 public:
  Progress(std::string what, int total)
      : what_(std::move(what)), total_(total), tty_(isatty(fileno(stderr)) != 0),
        start_(std::chrono::steady_clock::now()) {}
  ~Progress() { finish(); }

  // Safe to call from several threads.
  void update(int done) {
    if (!tty_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (done < total_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double s = std::chrono::duration<double>(now - start_).count();
    std::fprintf(stderr, "\r%s: %d/%d (%.1f s)   ", what_.c_str(), done, total_, s);
    std::fflush(stderr);
    drawn_ = true;
  }
  void finish() {
    if (!tty_ || !drawn_) return;
    std::fprintf(stderr, "\r%*s\r", static_cast<int>(what_.size()) + 32, "");
    std::fflush(stderr);
    drawn_ = false;
  }

 private:
  std::string what_;
  int total_;
  bool tty_;
  bool drawn_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_, last_{};
};

}  // namespace holistic::cli
