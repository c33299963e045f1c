#include "xvfb.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>

namespace urushi::xvfb_testing {

std::string find_xvfb() {
  std::string path_list = std::getenv("PATH") ? std::getenv("PATH") : "";
  path_list += ":/usr/bin";
  std::stringstream folders(path_list);
  for (std::string folder; std::getline(folders, folder, ':');) {
    if (folder.empty()) continue;
    const std::filesystem::path candidate = std::filesystem::path(folder) / "Xvfb";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

Result<std::unique_ptr<Xvfb>> Xvfb::start(const std::string& binary, int width, int height) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) return Error{"Xvfb: pipe failed"};
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) return Error{"Xvfb: fork failed"};
  if (pid == 0) {
    // The server dies with the test process, however the test ends.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    ::close(pipe_fds[0]);
    const int quiet = ::open("/dev/null", O_WRONLY);
    if (quiet >= 0) ::dup2(quiet, STDOUT_FILENO), ::dup2(quiet, STDERR_FILENO);
    const std::string fd = std::to_string(pipe_fds[1]);
    const std::string screen = std::to_string(width) + "x" + std::to_string(height) + "x24";
    ::execl(binary.c_str(), "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", screen.c_str(), "-nolisten", "tcp",
            "-noreset", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  // Xvfb writes the display number once it listens: then clients can connect.
  std::string number;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (number.empty() || number.back() != '\n') {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd waiting{pipe_fds[0], POLLIN, 0};
    if (left.count() <= 0 || ::poll(&waiting, 1, int(left.count())) <= 0) break;
    char c;
    if (::read(pipe_fds[0], &c, 1) != 1) break;  // the server died before it listened
    number += c;
  }
  ::close(pipe_fds[0]);
  if (number.empty() || number.back() != '\n') {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    return Error{"Xvfb: " + binary + " did not start (no display number within 20 s)"};
  }
  number.pop_back();
  return std::unique_ptr<Xvfb>(new Xvfb(pid, ":" + number));
}

Xvfb::~Xvfb() {
  ::kill(pid_, SIGTERM);
  for (int i = 0; i < 200; ++i) {  // up to 2 s, then no more politeness
    if (::waitpid(pid_, nullptr, WNOHANG) == pid_) return;
    ::usleep(10000);
  }
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, nullptr, 0);
}

}  // namespace urushi::xvfb_testing
