#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>

#include "platform/capture/v4l2_io.h"

namespace urushi::capture {
namespace {

class KernelV4l2Io final : public V4l2Io {
 public:
  std::vector<std::string> device_paths() override {
    std::vector<std::pair<int, std::string>> found;
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator("/dev", error)) {
      const std::string name = entry.path().filename().string();
      if (name.size() <= 5 || name.compare(0, 5, "video") != 0) continue;
      if (!std::all_of(name.begin() + 5, name.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
      found.emplace_back(std::stoi(name.substr(5)), entry.path().string());
    }
    std::sort(found.begin(), found.end());
    std::vector<std::string> paths;
    for (auto& [number, path] : found) paths.push_back(path);
    return paths;
  }
  int open(const std::string& path, int flags) override { return result(::open(path.c_str(), flags | O_CLOEXEC)); }
  int close(int fd) override { return result(::close(fd)); }
  int ioctl(int fd, unsigned long request, void* arg) override { return result(::ioctl(fd, request, arg)); }
  void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset, int* error) override {
    void* address = ::mmap(nullptr, length, prot, flags, fd, offset);
    if (address != MAP_FAILED) return address;
    *error = errno;
    return nullptr;
  }
  int munmap(void* address, std::size_t length) override { return result(::munmap(address, length)); }
  int poll(int fd, short events, int timeout_ms) override {
    pollfd p{fd, events, 0};
    const int n = ::poll(&p, 1, timeout_ms);
    return n > 0 ? p.revents : result(n);
  }

 private:
  static int result(int value) { return value < 0 ? -errno : value; }
};

}  // namespace

std::shared_ptr<V4l2Io> kernel_v4l2_io() {
  return std::make_shared<KernelV4l2Io>();
}

}  // namespace urushi::capture
