// A private X server for the window tests: Xvfb on a display number it picks itself (-displayfd, so two test
// processes never race for one), killed when this object dies and also when the test process dies (a crashed
// test must not leave servers behind).
#pragma once

#include <sys/types.h>

#include <memory>
#include <string>

#include "core/base/result.h"

namespace urushi::xvfb_testing {

// The Xvfb binary on PATH (or /usr/bin), or "" when it is not installed.
std::string find_xvfb();

class Xvfb {
 public:
  // Starts the server with one screen of the given size, 24-bit colour, no TCP; waits until it accepts clients.
  static Result<std::unique_ptr<Xvfb>> start(const std::string& binary, int width, int height);
  ~Xvfb();
  Xvfb(const Xvfb&) = delete;
  Xvfb& operator=(const Xvfb&) = delete;

  const std::string& display() const { return display_; }  // ":N"
  pid_t pid() const { return pid_; }

 private:
  Xvfb(pid_t pid, std::string display) : pid_(pid), display_(std::move(display)) {}
  pid_t pid_;
  std::string display_;
};

}  // namespace urushi::xvfb_testing
