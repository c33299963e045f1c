// The project's own thin V4L2 wrapper (issue 6): the handful of system calls a V4L2 client makes, behind
// one interface so the camera code (v4l2_camera.cpp) runs unchanged over the kernel (kernel_v4l2_io) or
// over the in-process emulated device the tests use (tests/capture/emulated_v4l2.h), which speaks the same
// ioctl protocol with the same structs from <linux/videodev2.h>. Nothing here interprets V4L2: retries on
// EINTR/EAGAIN, errors and policy are the camera's.
//
// Every call returns as the kernel does, but with the errno in the value instead of a global: an int call
// gives >= 0 on success and -errno on failure; mmap gives nullptr and sets *error.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace urushi::capture {

class V4l2Io {
 public:
  virtual ~V4l2Io() = default;
  // The device nodes that may be cameras ("/dev/video0", …), in numeric order.
  virtual std::vector<std::string> device_paths() = 0;
  virtual int open(const std::string& path, int flags) = 0;
  virtual int close(int fd) = 0;
  virtual int ioctl(int fd, unsigned long request, void* arg) = 0;
  virtual void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset, int* error) = 0;
  virtual int munmap(void* address, std::size_t length) = 0;
  // poll(2) on one descriptor: the returned events (> 0), 0 on timeout, -errno.
  virtual int poll(int fd, short events, int timeout_ms) = 0;
};

// The real thing: the kernel's system calls.
std::shared_ptr<V4l2Io> kernel_v4l2_io();

}  // namespace urushi::capture
