// A progress bar on stderr for command-line work that takes longer than a second: silent until a second has
// passed (quick jobs print nothing), then redrawn in place at most ten times a second, and only when stderr is a
// terminal, so that logs and tests see no control characters. Thread-safe: workers may call advance().
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace urushi::cli {

class Progress {
 public:
  Progress(std::string label, std::size_t total);
  ~Progress();  // ends the line if a bar was drawn
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(std::size_t steps = 1);

 private:
  void draw(std::size_t done);
  std::string label_;
  std::size_t total_;
  std::atomic<std::size_t> done_{0};
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::mutex mutex_;
  bool terminal_;
  bool drawn_ = false;
};

}  // namespace urushi::cli
