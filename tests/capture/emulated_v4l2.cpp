#include "tests/capture/emulated_v4l2.h"

#include <linux/videodev2.h>
#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

#include "core/image/colour.h"

namespace urushi::capture {
namespace {

std::uint32_t code_of(const std::string& name) {
  std::string p = (name + "    ").substr(0, 4);
  return v4l2_fourcc(p[0], p[1], p[2], p[3]);
}

// A 2×2 box filter: the half-size mode of a sensor that bins.
ImageRgba8 half_of(const ImageRgba8& image) {
  ImageRgba8 half(image.width() / 2, image.height() / 2);
  for (int y = 0; y < half.height(); ++y)
    for (int x = 0; x < half.width(); ++x) {
      int r = 0, g = 0, b = 0;
      for (int k = 0; k < 4; ++k) {
        const Rgba8& p = image.at(2 * x + k % 2, 2 * y + k / 2);
        r += p.r, g += p.g, b += p.b;
      }
      half.at(x, y) = {std::uint8_t((r + 2) / 4), std::uint8_t((g + 2) / 4), std::uint8_t((b + 2) / 4), 255};
    }
  return half;
}

constexpr std::uint32_t kOffsetStride = 1u << 24;  // QUERYBUF's m.offset of buffer i: i × stride

}  // namespace

EmulatedV4l2::EmulatedV4l2(EmulatedV4l2Config config) : config_(std::move(config)) {
  half_scene_ = half_of(config_.scene);
  fourcc_ = code_of(config_.fourccs.front());
  width_ = static_cast<std::uint32_t>(config_.scene.width());
  height_ = static_cast<std::uint32_t>(config_.scene.height());
  controls_ = {{V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_APERTURE_PRIORITY},
               {V4L2_CID_EXPOSURE_AUTO_PRIORITY, 0},
               {V4L2_CID_EXPOSURE_ABSOLUTE, config_.exposure_default},
               {V4L2_CID_GAIN, config_.gain_default},
               {V4L2_CID_AUTO_WHITE_BALANCE, 1},
               {V4L2_CID_WHITE_BALANCE_TEMPERATURE, 4600}};
  sensor_exposure_ = config_.exposure_default;
}

std::vector<std::string> EmulatedV4l2::device_paths() {
  if (vanished_) return {};
  return {config_.path};
}

int EmulatedV4l2::open(const std::string& path, int) {
  if (vanished_ || path != config_.path) return -ENOENT;
  fds_.push_back(next_fd_);
  return next_fd_++;
}

int EmulatedV4l2::close(int fd) {
  auto it = std::find(fds_.begin(), fds_.end(), fd);
  if (it == fds_.end()) return -EBADF;
  fds_.erase(it);
  if (owner_ == fd) {  // the kernel frees a closed file's buffers
    streaming_ = false;
    buffers_.clear();
    done_.clear();
    owner_ = -1;
  }
  return 0;
}

double EmulatedV4l2::frame_interval_s() const {
  const auto& [n, d] = config_.intervals[interval_index_];
  return double(n) / d;
}
int EmulatedV4l2::interval_units() const {
  return static_cast<int>(std::floor(frame_interval_s() / 100e-6 + 1e-9));
}

int EmulatedV4l2::control_value(std::uint32_t id) const {
  for (auto& [cid, value] : controls_)
    if (cid == id) return value;
  return 0;
}

ImageRgba8 EmulatedV4l2::exposed_scene() const {
  const ImageRgba8& scene = int(width_) == config_.scene.width() ? config_.scene : half_scene_;
  const double factor = sensor_exposure_ * 100e-6 * (double(control_value(V4L2_CID_GAIN)) / config_.gain_default) /
                        config_.scene_exposure_s;
  ImageRgba8 out = scene;
  if (std::abs(factor - 1) < 1e-9) return out;
  for (Rgba8& p : out.pixels()) {
    p.r = linear_to_srgb8(float(srgb8_to_linear(p.r) * factor));
    p.g = linear_to_srgb8(float(srgb8_to_linear(p.g) * factor));
    p.b = linear_to_srgb8(float(srgb8_to_linear(p.b) * factor));
  }
  return out;
}

void EmulatedV4l2::take_frame(std::uint32_t index) {
  if (stalled) return;
  while (!pending_exposure_.empty() && pending_exposure_.front().first <= sequence_) {
    sensor_exposure_ = pending_exposure_.front().second;
    pending_exposure_.pop_front();
  }
  const ImageRgba8 image = exposed_scene();
  std::vector<std::uint8_t> bytes;
  if (fourcc_ == V4L2_PIX_FMT_YUYV) bytes = rgba_to_yuyv(image, config_.yuv_colorimetry);
  if (fourcc_ == V4L2_PIX_FMT_NV12) bytes = rgba_to_nv12(image, config_.yuv_colorimetry);
  if (fourcc_ == V4L2_PIX_FMT_MJPEG) bytes = rgba_to_mjpeg(image, config_.mjpeg_quality).value();
  Buffer& b = buffers_[index];
  const std::size_t n = std::min(bytes.size(), b.memory.size());
  std::memcpy(b.memory.data(), bytes.data(), n);
  b.bytesused = short_frame_bytes ? *short_frame_bytes : static_cast<std::uint32_t>(n);
  b.flags = (damaged_sequence && *damaged_sequence == sequence_) ? V4L2_BUF_FLAG_ERROR : 0;
  b.sequence = sequence_;
  b.timestamp_s = clock_s_;
  b.queued = false;
  taken_.push_back({sequence_, sensor_exposure_, clock_s_});
  clock_s_ += std::max(frame_interval_s(), sensor_exposure_ * 100e-6);
  ++sequence_;
  done_.push_back(index);
}

int EmulatedV4l2::ioctl(int fd, unsigned long request, void* arg) {
  if (std::find(fds_.begin(), fds_.end(), fd) == fds_.end()) return -EBADF;
  if (vanished_) return -ENODEV;
  if (eintr_next > 0) {
    --eintr_next;
    ++eintr_seen;
    return -EINTR;
  }
  return ioctl_checked(fd, request, arg);
}

int EmulatedV4l2::ioctl_checked(int fd, unsigned long request, void* arg) {
  const std::uint32_t capture_type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  switch (request) {
    case VIDIOC_QUERYCAP: {
      auto& cap = *static_cast<v4l2_capability*>(arg);
      cap = {};
      std::snprintf(reinterpret_cast<char*>(cap.driver), sizeof cap.driver, "uvcvideo");
      std::snprintf(reinterpret_cast<char*>(cap.card), sizeof cap.card, "%s", config_.card.c_str());
      std::snprintf(reinterpret_cast<char*>(cap.bus_info), sizeof cap.bus_info, "emulated");
      cap.device_caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
      cap.capabilities = cap.device_caps | V4L2_CAP_DEVICE_CAPS | V4L2_CAP_META_CAPTURE;
      return 0;
    }
    case VIDIOC_ENUM_FMT: {
      auto& d = *static_cast<v4l2_fmtdesc*>(arg);
      if (d.type != capture_type || d.index >= config_.fourccs.size()) return -EINVAL;
      d.pixelformat = code_of(config_.fourccs[d.index]);
      d.flags = d.pixelformat == V4L2_PIX_FMT_MJPEG ? V4L2_FMT_FLAG_COMPRESSED : 0;
      std::snprintf(reinterpret_cast<char*>(d.description), sizeof d.description, "%s",
                    config_.fourccs[d.index].c_str());
      return 0;
    }
    case VIDIOC_ENUM_FRAMESIZES: {
      auto& s = *static_cast<v4l2_frmsizeenum*>(arg);
      const bool offered = std::any_of(config_.fourccs.begin(), config_.fourccs.end(),
                                       [&](const std::string& f) { return code_of(f) == s.pixel_format; });
      if (!offered || s.index > 1) return -EINVAL;
      s.type = V4L2_FRMSIZE_TYPE_DISCRETE;
      const ImageRgba8& image = s.index == 0 ? config_.scene : half_scene_;
      s.discrete = {std::uint32_t(image.width()), std::uint32_t(image.height())};
      return 0;
    }
    case VIDIOC_ENUM_FRAMEINTERVALS: {
      auto& e = *static_cast<v4l2_frmivalenum*>(arg);
      const bool size_ok = (int(e.width) == config_.scene.width() && int(e.height) == config_.scene.height()) ||
                           (int(e.width) == half_scene_.width() && int(e.height) == half_scene_.height());
      if (!size_ok || e.index >= config_.intervals.size()) return -EINVAL;
      e.type = V4L2_FRMIVAL_TYPE_DISCRETE;
      e.discrete = {config_.intervals[e.index].first, config_.intervals[e.index].second};
      return 0;
    }
    case VIDIOC_G_FMT:
    case VIDIOC_S_FMT:
    case VIDIOC_TRY_FMT: {
      auto& f = *static_cast<v4l2_format*>(arg);
      if (f.type != capture_type) return -EINVAL;
      if (request == VIDIOC_S_FMT) {
        if (busy_elsewhere || owned_by_other(fd) || streaming_) return -EBUSY;
        const std::uint32_t wanted = f.fmt.pix.pixelformat;
        const bool offered = std::any_of(config_.fourccs.begin(), config_.fourccs.end(),
                                         [&](const std::string& c) { return code_of(c) == wanted; });
        fourcc_ = offered ? wanted : code_of(config_.fourccs.front());
        // The nearest size offered, as drivers do instead of refusing.
        const ImageRgba8& a = config_.scene;
        const ImageRgba8& b = half_scene_;
        auto distance = [&](const ImageRgba8& i) {
          return std::abs(i.width() - int(f.fmt.pix.width)) + std::abs(i.height() - int(f.fmt.pix.height));
        };
        const ImageRgba8& chosen = distance(a) <= distance(b) ? a : b;
        width_ = std::uint32_t(chosen.width());
        height_ = std::uint32_t(chosen.height());
        owner_ = fd;
      }
      auto& pix = f.fmt.pix;
      pix = {};
      pix.width = width_;
      pix.height = height_;
      pix.pixelformat = fourcc_;
      pix.field = V4L2_FIELD_NONE;
      pix.bytesperline = fourcc_ == V4L2_PIX_FMT_YUYV ? width_ * 2 : fourcc_ == V4L2_PIX_FMT_NV12 ? width_ : 0;
      pix.sizeimage = fourcc_ == V4L2_PIX_FMT_MJPEG  ? width_ * height_ * 4 + 4096
                      : fourcc_ == V4L2_PIX_FMT_YUYV ? width_ * height_ * 2
                                                     : width_ * height_ * 3 / 2;
      if (fourcc_ == V4L2_PIX_FMT_MJPEG) {
        pix.colorspace = V4L2_COLORSPACE_JPEG;
      } else {
        const Colorimetry& c = config_.yuv_colorimetry;
        if (c.matrix == YcbcrMatrix::kBt601 && !c.full_range) {
          pix.colorspace = V4L2_COLORSPACE_SRGB;  // which implies BT.601 and limited range for YUV
        } else {
          pix.colorspace = c.matrix == YcbcrMatrix::kBt709 ? V4L2_COLORSPACE_REC709 : V4L2_COLORSPACE_SMPTE170M;
          pix.ycbcr_enc = c.matrix == YcbcrMatrix::kBt709 ? V4L2_YCBCR_ENC_709 : V4L2_YCBCR_ENC_601;
          pix.quantization = c.full_range ? V4L2_QUANTIZATION_FULL_RANGE : V4L2_QUANTIZATION_LIM_RANGE;
        }
      }
      return 0;
    }
    case VIDIOC_G_PARM:
    case VIDIOC_S_PARM: {
      auto& p = *static_cast<v4l2_streamparm*>(arg);
      if (p.type != capture_type) return -EINVAL;
      if (request == VIDIOC_S_PARM) {
        if (streaming_ || owned_by_other(fd)) return -EBUSY;
        const double wanted = p.parm.capture.timeperframe.denominator ? double(p.parm.capture.timeperframe.numerator) /
                                                                            p.parm.capture.timeperframe.denominator
                                                                      : 0;
        std::size_t best = 0;
        for (std::size_t i = 0; i < config_.intervals.size(); ++i) {
          const double s = double(config_.intervals[i].first) / config_.intervals[i].second;
          const double b = double(config_.intervals[best].first) / config_.intervals[best].second;
          if (std::abs(s - wanted) < std::abs(b - wanted)) best = i;
        }
        interval_index_ = best;
        for (auto& [id, value] : controls_)  // the exposure control is capped by the new interval
          if (id == V4L2_CID_EXPOSURE_ABSOLUTE) value = std::min(value, interval_units());
      }
      p.parm.capture = {};
      p.parm.capture.capability = V4L2_CAP_TIMEPERFRAME;
      p.parm.capture.timeperframe = {config_.intervals[interval_index_].first,
                                     config_.intervals[interval_index_].second};
      p.parm.capture.readbuffers = 0;
      return 0;
    }
    case VIDIOC_QUERYCTRL: {
      auto& q = *static_cast<v4l2_queryctrl*>(arg);
      const std::uint32_t id = q.id;
      q = {};
      q.id = id;
      switch (id) {
        case V4L2_CID_EXPOSURE_AUTO:
          q.type = V4L2_CTRL_TYPE_MENU, q.minimum = 0, q.maximum = 3, q.step = 1, q.default_value = 3;
          break;
        case V4L2_CID_EXPOSURE_AUTO_PRIORITY:
        case V4L2_CID_AUTO_WHITE_BALANCE:
          q.type = V4L2_CTRL_TYPE_BOOLEAN, q.minimum = 0, q.maximum = 1, q.step = 1,
          q.default_value = id == V4L2_CID_AUTO_WHITE_BALANCE;
          break;
        case V4L2_CID_EXPOSURE_ABSOLUTE:
          q.type = V4L2_CTRL_TYPE_INTEGER, q.minimum = config_.exposure_min, q.maximum = config_.exposure_max;
          q.step = config_.exposure_step, q.default_value = config_.exposure_default;
          if (control_value(V4L2_CID_EXPOSURE_AUTO) != V4L2_EXPOSURE_MANUAL) q.flags = V4L2_CTRL_FLAG_INACTIVE;
          break;
        case V4L2_CID_GAIN:
          q.type = V4L2_CTRL_TYPE_INTEGER, q.minimum = config_.gain_min, q.maximum = config_.gain_max, q.step = 1;
          q.default_value = config_.gain_default;
          break;
        case V4L2_CID_WHITE_BALANCE_TEMPERATURE:
          q.type = V4L2_CTRL_TYPE_INTEGER, q.minimum = 2800, q.maximum = 6500, q.step = 10, q.default_value = 4600;
          break;
        default:
          return -EINVAL;
      }
      std::snprintf(reinterpret_cast<char*>(q.name), sizeof q.name, "control %u", id);
      return 0;
    }
    case VIDIOC_G_CTRL:
    case VIDIOC_S_CTRL: {
      auto& c = *static_cast<v4l2_control*>(arg);
      auto it = std::find_if(controls_.begin(), controls_.end(), [&](auto& entry) { return entry.first == c.id; });
      if (it == controls_.end()) return -EINVAL;
      if (request == VIDIOC_G_CTRL) {
        c.value = it->second;
        return 0;
      }
      int value = c.value;
      switch (c.id) {
        case V4L2_CID_EXPOSURE_AUTO:
          if (value != V4L2_EXPOSURE_MANUAL && value != V4L2_EXPOSURE_APERTURE_PRIORITY) return -EINVAL;
          break;
        case V4L2_CID_EXPOSURE_ABSOLUTE: {
          if (control_value(V4L2_CID_EXPOSURE_AUTO) != V4L2_EXPOSURE_MANUAL) return -EACCES;
          if (value < config_.exposure_min || value > config_.exposure_max) return -ERANGE;
          const int step = config_.exposure_step;
          value = config_.exposure_min + (value - config_.exposure_min + step / 2) / step * step;
          value = std::min({value, config_.exposure_max, interval_units()});
          pending_exposure_.push_back({sequence_ + config_.latency_frames, value});
          break;
        }
        case V4L2_CID_GAIN:
          if (value < config_.gain_min || value > config_.gain_max) return -ERANGE;
          break;
        case V4L2_CID_WHITE_BALANCE_TEMPERATURE:
          if (control_value(V4L2_CID_AUTO_WHITE_BALANCE)) return -EACCES;
          value = std::clamp(value, 2800, 6500);
          break;
        default:
          value = value != 0;
      }
      it->second = value;
      c.value = value;
      return 0;
    }
    case VIDIOC_REQBUFS: {
      auto& r = *static_cast<v4l2_requestbuffers*>(arg);
      if (r.type != capture_type || r.memory != V4L2_MEMORY_MMAP) return -EINVAL;
      if (busy_elsewhere || owned_by_other(fd) || streaming_) return -EBUSY;
      if (std::any_of(buffers_.begin(), buffers_.end(), [](const Buffer& b) { return b.mapped; })) return -EBUSY;
      buffers_.clear();
      done_.clear();
      if (r.count == 0) return 0;
      r.count = std::clamp<std::uint32_t>(r.count, 2, 8);
      v4l2_format f{};
      f.type = capture_type;
      (void)ioctl_checked(fd, VIDIOC_G_FMT, &f);
      buffers_.resize(r.count);
      for (Buffer& b : buffers_) b.memory.assign(f.fmt.pix.sizeimage, 0);
      owner_ = fd;
      return 0;
    }
    case VIDIOC_QUERYBUF:
    case VIDIOC_QBUF:
    case VIDIOC_DQBUF: {
      auto& b = *static_cast<v4l2_buffer*>(arg);
      if (b.type != capture_type || b.memory != V4L2_MEMORY_MMAP || owned_by_other(fd)) return -EINVAL;
      if (request == VIDIOC_DQBUF) {
        if (eagain_next > 0) {
          --eagain_next;
          ++eagain_seen;
          return -EAGAIN;
        }
        if (!streaming_) return -EINVAL;
        if (done_.empty()) return -EAGAIN;
        b.index = done_.front();
        done_.pop_front();
        if (vanish_after && ++dequeued_ >= *vanish_after) vanished_ = true;  // this frame still arrives
      }
      if (b.index >= buffers_.size()) return -EINVAL;
      Buffer& buffer = buffers_[b.index];
      if (request == VIDIOC_QBUF) {
        if (buffer.queued || std::find(done_.begin(), done_.end(), b.index) != done_.end()) return -EINVAL;
        buffer.queued = true;
        if (streaming_) take_frame(b.index);
      }
      b.length = static_cast<std::uint32_t>(buffer.memory.size());
      b.m.offset = b.index * kOffsetStride;
      b.bytesused = buffer.bytesused;
      b.sequence = static_cast<std::uint32_t>(buffer.sequence);
      b.field = V4L2_FIELD_NONE;
      b.timestamp.tv_sec = static_cast<long>(buffer.timestamp_s);
      b.timestamp.tv_usec = static_cast<long>((buffer.timestamp_s - std::floor(buffer.timestamp_s)) * 1e6);
      b.flags = (request == VIDIOC_DQBUF ? buffer.flags : 0) | V4L2_BUF_FLAG_MAPPED | V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
      if (buffer.queued) b.flags |= V4L2_BUF_FLAG_QUEUED;
      return 0;
    }
    case VIDIOC_STREAMON:
    case VIDIOC_STREAMOFF: {
      if (*static_cast<int*>(arg) != int(capture_type) || owned_by_other(fd)) return -EINVAL;
      if (request == VIDIOC_STREAMOFF) {
        streaming_ = false;
        done_.clear();
        for (Buffer& b : buffers_) b.queued = false;
        return 0;
      }
      if (buffers_.empty()) return -EINVAL;
      if (streaming_) return 0;
      streaming_ = true;
      for (std::uint32_t i = 0; i < buffers_.size(); ++i)
        if (buffers_[i].queued) take_frame(i);
      return 0;
    }
    default:
      return -ENOTTY;
  }
}

void* EmulatedV4l2::mmap(std::size_t length, int, int, int fd, off_t offset, int* error) {
  const std::size_t index = static_cast<std::size_t>(offset) / kOffsetStride;
  if (vanished_) {
    *error = ENODEV;
    return nullptr;
  }
  if (std::find(fds_.begin(), fds_.end(), fd) == fds_.end() || offset % kOffsetStride || index >= buffers_.size() ||
      length > buffers_[index].memory.size()) {
    *error = EINVAL;
    return nullptr;
  }
  buffers_[index].mapped = true;
  ++mappings_;
  return buffers_[index].memory.data();
}

int EmulatedV4l2::munmap(void* address, std::size_t) {
  for (Buffer& b : buffers_)
    if (b.mapped && b.memory.data() == address) {
      b.mapped = false;
      --mappings_;
      return 0;
    }
  return -EINVAL;
}

int EmulatedV4l2::poll(int fd, short, int timeout_ms) {
  if (std::find(fds_.begin(), fds_.end(), fd) == fds_.end()) return POLLNVAL;
  if (vanished_) return POLLERR | POLLHUP;
  if (eintr_next > 0) {
    --eintr_next;
    ++eintr_seen;
    return -EINTR;
  }
  if (!done_.empty()) return POLLIN | POLLRDNORM;
  if (!streaming_) return POLLERR;
  std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
  return 0;
}

}  // namespace urushi::capture
