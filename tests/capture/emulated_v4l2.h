// An in-process V4L2 capture device behind V4l2Io (issue 6): there is no camera and no way to load a virtual
// camera driver on the build machines, so the V4L2 backend is tested against this, which speaks the ioctl
// protocol of <linux/videodev2.h> the way a UVC driver (uvcvideo + videobuf2) does — QUERYCAP, ENUM_FMT,
// ENUM_FRAMESIZES/INTERVALS, G/S_FMT (nearest size on a mismatch), G/S_PARM (EBUSY while streaming),
// QUERYCTRL/G/S_CTRL, REQBUFS/QUERYBUF/mmap/QBUF/DQBUF/STREAMON/STREAMOFF — with no real waiting.
//
// Frames are the fixture scene scaled by exposure × gain / scene_exposure_s in linear light, encoded as
// YUYV or NV12 (with the colorimetry the device reports) or MJPEG. A frame is taken as soon as a buffer is
// queued while streaming, so every queued buffer holds a frame taken with the settings of that moment; a
// new exposure reaches the sensor `latency_frames` frames after the control is set. Hence after a change
// the camera first gets queue_depth + latency_frames stale frames, as with real UVC cameras.
//
// Exposure is V4L2_CID_EXPOSURE_ABSOLUTE in 100 µs units, quantised to its step and capped by the frame
// interval; setting it while V4L2_CID_EXPOSURE_AUTO is not manual fails (EACCES), as uvcvideo does.
// Faults to inject: EINTR, EAGAIN, a damaged buffer, a short (wrong-size) frame, a stall, a device busy in
// another program, and a device that vanishes mid-stream (ENODEV on everything after).
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "core/image/image.h"
#include "platform/capture/convert.h"
#include "platform/capture/v4l2_io.h"

namespace urushi::capture {

struct EmulatedV4l2Config {
  std::string path = "/dev/video0";
  std::string card = "Emulated UVC camera";
  ImageRgba8 scene;                // offered at its size and at half its size (both even)
  double scene_exposure_s = 0.01;  // the exposure × gain at which a frame is the scene itself
  std::vector<std::string> fourccs = {"YUYV", "MJPG", "NV12"};
  Colorimetry yuv_colorimetry;  // reported for YUYV/NV12 (BT.601 limited is reported as "default")
  int mjpeg_quality = 95;
  // Frame intervals as numerator/denominator seconds.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> intervals = {{1, 30}, {1, 15}, {1, 5}, {1, 2}, {1, 1}};
  int exposure_min = 1, exposure_max = 10000, exposure_step = 1, exposure_default = 156;  // 100 µs units
  int gain_min = 0, gain_max = 255, gain_default = 64;
  int latency_frames = 2;
};

class EmulatedV4l2 final : public V4l2Io {
 public:
  explicit EmulatedV4l2(EmulatedV4l2Config config);

  std::vector<std::string> device_paths() override;
  int open(const std::string& path, int flags) override;
  int close(int fd) override;
  int ioctl(int fd, unsigned long request, void* arg) override;
  void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset, int* error) override;
  int munmap(void* address, std::size_t length) override;
  int poll(int fd, short events, int timeout_ms) override;

  // Faults, consumed as they happen.
  int eintr_next = 0;                              // the next N poll/ioctl calls fail with EINTR
  int eagain_next = 0;                             // the next N DQBUFs find nothing (EAGAIN)
  std::optional<std::uint64_t> damaged_sequence;   // that frame comes back with V4L2_BUF_FLAG_ERROR
  std::optional<std::uint64_t> vanish_after;       // unplugged after this many frames were dequeued
  std::optional<std::uint32_t> short_frame_bytes;  // every frame's bytesused (a wrong-size frame)
  bool busy_elsewhere = false;                     // another program streams: S_FMT/REQBUFS give EBUSY
  bool stalled = false;                            // no frame ever arrives

  // What happened, for the tests.
  struct Taken {
    std::uint64_t sequence;
    int exposure_units;  // what the sensor used
    double timestamp_s;
  };
  const std::vector<Taken>& taken() const { return taken_; }
  double frame_interval_s() const;
  int open_files() const { return static_cast<int>(fds_.size()); }
  int mappings() const { return mappings_; }
  bool streaming() const { return streaming_; }
  int eintr_seen = 0, eagain_seen = 0;

 private:
  struct Buffer {
    std::vector<std::uint8_t> memory;
    bool queued = false, mapped = false;
    std::uint32_t bytesused = 0, flags = 0;
    std::uint64_t sequence = 0;
    double timestamp_s = 0;
  };
  int ioctl_checked(int fd, unsigned long request, void* arg);
  bool owned_by_other(int fd) const { return owner_ >= 0 && owner_ != fd; }
  void take_frame(std::uint32_t index);
  int control_value(std::uint32_t id) const;
  int interval_units() const;
  ImageRgba8 exposed_scene() const;

  EmulatedV4l2Config config_;
  ImageRgba8 half_scene_;
  std::vector<int> fds_;
  int next_fd_ = 100, owner_ = -1;
  bool vanished_ = false, streaming_ = false;
  std::uint32_t fourcc_, width_, height_;
  std::size_t interval_index_ = 0;
  std::vector<std::pair<std::uint32_t, int>> controls_;
  std::vector<Buffer> buffers_;
  std::deque<std::uint32_t> done_;
  std::deque<std::pair<std::uint64_t, int>> pending_exposure_;  // (first sequence, units)
  int sensor_exposure_;
  std::uint64_t sequence_ = 0, dequeued_ = 0;
  double clock_s_ = 0;
  int mappings_ = 0;
  std::vector<Taken> taken_;
};

}  // namespace urushi::capture
