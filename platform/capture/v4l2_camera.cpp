#include "platform/capture/v4l2_camera.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>
#include <utility>

#include "platform/capture/convert.h"

namespace urushi::capture {
namespace {

// V4L2_CID_EXPOSURE_ABSOLUTE counts in units of 100 µs (V4L2 camera control reference).
constexpr double kExposureUnit_s = 100e-6;

std::string fourcc_name(std::uint32_t fourcc) {
  std::string name(4, ' ');
  for (int i = 0; i < 4; ++i) name[i] = static_cast<char>((fourcc >> (8 * i)) & 0xff);
  while (!name.empty() && name.back() == ' ') name.pop_back();
  return name;
}
std::uint32_t fourcc_code(const std::string& name) {
  std::string padded = (name + "    ").substr(0, 4);
  return v4l2_fourcc(padded[0], padded[1], padded[2], padded[3]);
}
bool converted(std::uint32_t fourcc) {
  return fourcc == V4L2_PIX_FMT_YUYV || fourcc == V4L2_PIX_FMT_MJPEG || fourcc == V4L2_PIX_FMT_NV12;
}

std::string describe(int error) {
  switch (error) {
    case ENOENT:
    case ENXIO:
      return "no such device";
    case ENODEV:
      return "the camera vanished (unplugged?)";
    case EBUSY:
      return "busy: the camera is in use by another program";
    case EACCES:
    case EPERM:
      return "permission denied (is this user in the 'video' group?)";
    default:
      return std::strerror(error);
  }
}

struct Interval {
  std::uint32_t numerator = 0, denominator = 0;  // seconds per frame, as V4L2 gives it
  double seconds() const { return denominator ? double(numerator) / denominator : 0; }
};

class V4l2Camera final : public Camera {
 public:
  V4l2Camera(std::shared_ptr<V4l2Io> io, int fd, CameraInfo info)
      : io_(std::move(io)), fd_(fd), info_(std::move(info)) {
    v4l2_control control{V4L2_CID_EXPOSURE_ABSOLUTE, 0};
    if (call(VIDIOC_G_CTRL, &control) >= 0) exposure_s_ = control.value * kExposureUnit_s;
  }
  ~V4l2Camera() override {
    release_buffers();
    io_->close(fd_);
  }
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;

  const CameraInfo& info() const override { return info_; }

  std::vector<FrameFormat> formats() override {
    std::vector<FrameFormat> result;
    for (std::uint32_t fourcc : offered_fourccs()) {
      if (!converted(fourcc)) continue;
      for (auto [width, height] : frame_sizes(fourcc)) {
        FrameFormat format{fourcc_name(fourcc), width, height, {}};
        for (const Interval& interval : frame_intervals(fourcc, width, height))
          if (interval.numerator) format.frame_rates.push_back(1.0 / interval.seconds());
        result.push_back(std::move(format));
      }
    }
    return result;
  }

  std::vector<ControlRange> controls() override {
    std::vector<ControlRange> result;
    if (auto q = query(V4L2_CID_EXPOSURE_ABSOLUTE))
      result.push_back({"exposure_s", q->minimum * kExposureUnit_s, q->maximum * kExposureUnit_s,
                        q->step * kExposureUnit_s, read(V4L2_CID_EXPOSURE_ABSOLUTE).value_or(0) * kExposureUnit_s});
    if (auto q = query(V4L2_CID_GAIN)) {
      const double unity = q->default_value > 0 ? q->default_value : 1;
      result.push_back({"gain", q->minimum / unity, q->maximum / unity, q->step / unity,
                        read(V4L2_CID_GAIN).value_or(q->default_value) / unity});
    }
    if (auto q = query(V4L2_CID_WHITE_BALANCE_TEMPERATURE))
      result.push_back({"white_balance_K", double(q->minimum), double(q->maximum), double(q->step),
                        double(read(V4L2_CID_WHITE_BALANCE_TEMPERATURE).value_or(q->default_value))});
    return result;
  }

  Status configure(const FrameFormat& format) override {
    if (vanished_) return fail(ENODEV);
    release_buffers();
    const std::uint32_t fourcc = fourcc_code(format.fourcc);
    if (!converted(fourcc)) return error("format " + format.fourcc + " is not one urushi converts (YUYV, MJPG, NV12)");
    const std::vector<std::uint32_t> offered = offered_fourccs();
    if (vanished_) return fail(ENODEV);
    if (std::find(offered.begin(), offered.end(), fourcc) == offered.end()) {
      std::string list;
      for (std::uint32_t f : offered) list += (list.empty() ? "" : ", ") + fourcc_name(f);
      return error("does not offer the " + format.fourcc + " format (it offers " + (list.empty() ? "none" : list) +
                   ")");
    }
    v4l2_format f{};
    f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    f.fmt.pix.width = static_cast<std::uint32_t>(format.width);
    f.fmt.pix.height = static_cast<std::uint32_t>(format.height);
    f.fmt.pix.pixelformat = fourcc;
    f.fmt.pix.field = V4L2_FIELD_NONE;
    if (int r = call(VIDIOC_S_FMT, &f); r < 0) return fail(-r, "cannot set the " + format.fourcc + " format");
    // Drivers pick the nearest size they have instead of refusing: a different size is our error to give.
    if (f.fmt.pix.pixelformat != fourcc || int(f.fmt.pix.width) != format.width ||
        int(f.fmt.pix.height) != format.height)
      return error("does not offer " + size_name(format.width, format.height) + " in " + format.fourcc +
                   " (nearest: " + size_name(int(f.fmt.pix.width), int(f.fmt.pix.height)) + " " +
                   fourcc_name(f.fmt.pix.pixelformat) + ")");
    if (fourcc != V4L2_PIX_FMT_MJPEG && (format.width % 2 || format.height % 2))
      return error("odd frame size " + size_name(format.width, format.height) + " in " + format.fourcc);
    fourcc_ = fourcc;
    width_ = format.width;
    height_ = format.height;
    const std::uint32_t min_line = fourcc == V4L2_PIX_FMT_YUYV ? width_ * 2u : std::uint32_t(width_);
    bytes_per_line_ = std::max(f.fmt.pix.bytesperline, min_line);
    colorimetry_ = colorimetry_of(f.fmt.pix);
    intervals_ = frame_intervals(fourcc, width_, height_);
    if (Status s = set_interval(interval_for(exposure_s_)); !s) return s;
    return start_streaming();
  }

  Result<ExposureSetting> set_exposure(double exposure_s, double gain) override {
    if (vanished_) return fail(ENODEV);
    auto exposure = query(V4L2_CID_EXPOSURE_ABSOLUTE);
    if (vanished_) return fail(ENODEV);
    if (!exposure || !query(V4L2_CID_EXPOSURE_AUTO)) return error("has no manual exposure control");
    if (int r = write(V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_MANUAL); r < 0)
      return fail(-r, "cannot switch automatic exposure off");
    // Optional controls: a camera without them has nothing automatic to switch off there.
    if (query(V4L2_CID_EXPOSURE_AUTO_PRIORITY)) (void)write(V4L2_CID_EXPOSURE_AUTO_PRIORITY, 0);
    if (query(V4L2_CID_AUTOGAIN)) (void)write(V4L2_CID_AUTOGAIN, 0);
    if (query(V4L2_CID_AUTO_WHITE_BALANCE)) (void)write(V4L2_CID_AUTO_WHITE_BALANCE, 0);
    if (vanished_) return fail(ENODEV);

    ExposureSetting setting;
    const double wanted = exposure_s / kExposureUnit_s;
    setting.clamped = !(wanted >= exposure->minimum - 0.5 && wanted <= exposure->maximum + 0.5);
    const int units = quantise(wanted, *exposure);
    // Drivers cap the exposure by the frame interval: make the interval long enough first.
    if (!intervals_.empty()) {
      if (Status s = set_interval(interval_for(units * kExposureUnit_s)); !s) return s.error();
    }
    if (int r = write(V4L2_CID_EXPOSURE_ABSOLUTE, units); r < 0) return fail(-r, "cannot set the exposure");
    const auto read_back = read(V4L2_CID_EXPOSURE_ABSOLUTE);
    if (!read_back) return vanished_ ? fail(ENODEV) : error("cannot read the exposure back");
    if (std::abs(*read_back - units) > std::max(1, exposure->step) / 2) setting.clamped = true;
    exposure_s_ = *read_back * kExposureUnit_s;
    setting.exposure_s = exposure_s_;

    if (auto g = query(V4L2_CID_GAIN)) {
      // V4L2 gain has no unit; the driver's default is taken as unity, as UVC cameras ship it.
      const double unity = g->default_value > 0 ? g->default_value : 1;
      const double wanted_gain = gain * unity;
      if (!(wanted_gain >= g->minimum - 0.5 && wanted_gain <= g->maximum + 0.5)) setting.clamped = true;
      if (int r = write(V4L2_CID_GAIN, quantise(wanted_gain, *g)); r < 0) return fail(-r, "cannot set the gain");
      gain_ = read(V4L2_CID_GAIN).value_or(g->default_value) / unity;
    } else {
      if (std::abs(gain - 1) > 1e-9) setting.clamped = true;
      gain_ = 1;
    }
    setting.gain = gain_;
    if (vanished_) return fail(ENODEV);
    return setting;
  }

  Result<Frame> capture(double timeout_s) override {
    if (vanished_) return fail(ENODEV);
    if (!streaming_) return error("capture before configure: the camera is not streaming");
    using Clock = std::chrono::steady_clock;
    const auto deadline = Clock::now() + std::chrono::duration<double>(std::max(0.0, timeout_s));
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      const int events = io_->poll(fd_, POLLIN, static_cast<int>(std::max<long long>(0, left)));
      if (events == -EINTR) continue;
      if (events < 0) return fail(-events, "cannot wait for a frame");
      if (events == 0) {
        if (Clock::now() < deadline) continue;
        return error("no frame within " + seconds_name(timeout_s));
      }
      if (events & (POLLHUP | POLLNVAL)) return fail(ENODEV);
      v4l2_buffer b{};
      b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      b.memory = V4L2_MEMORY_MMAP;
      const int r = io_->ioctl(fd_, VIDIOC_DQBUF, &b);
      if (r == -EINTR || r == -EAGAIN) {  // a signal, or a wake-up with nothing to take yet: wait again
        if (Clock::now() >= deadline) return error("no frame within " + seconds_name(timeout_s));
        continue;
      }
      if (r < 0) return fail(-r, "cannot dequeue a frame");
      if (b.index >= buffers_.size())
        return error("the driver returned buffer " + std::to_string(b.index) + " of " +
                     std::to_string(buffers_.size()));
      buffers_[b.index].queued = false;
      Result<Frame> frame = convert(b);
      if (int q = queue(b.index); q < 0 && frame.ok()) (void)q;  // the next capture reports a vanished device
      return frame;
    }
  }

  int queue_depth() const override {
    return static_cast<int>(std::count_if(buffers_.begin(), buffers_.end(), [](const Buffer& b) { return b.queued; }));
  }

 private:
  struct Buffer {
    void* address = nullptr;
    std::size_t length = 0;
    bool queued = false;
  };

  // The ioctl, repeated when a signal interrupts it; ENODEV marks the camera vanished for good.
  int call(unsigned long request, void* arg) {
    int r;
    do r = io_->ioctl(fd_, request, arg);
    while (r == -EINTR);
    if (r == -ENODEV) vanished_ = true;
    return r;
  }
  Error error(const std::string& problem) const { return error_at(info_.id, problem); }
  Error fail(int error_number, const std::string& doing = "") {
    if (error_number == ENODEV) vanished_ = true;
    if (error_number == ENODEV || doing.empty()) return error(describe(error_number));
    return error(doing + ": " + describe(error_number));
  }
  static std::string size_name(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }
  static std::string seconds_name(double s) {
    char text[32];
    std::snprintf(text, sizeof text, "%g s", s);
    return text;
  }

  std::optional<v4l2_queryctrl> query(std::uint32_t id) {
    v4l2_queryctrl q{};
    q.id = id;
    if (call(VIDIOC_QUERYCTRL, &q) < 0 || (q.flags & V4L2_CTRL_FLAG_DISABLED)) return std::nullopt;
    return q;
  }
  std::optional<int> read(std::uint32_t id) {
    v4l2_control c{id, 0};
    if (call(VIDIOC_G_CTRL, &c) < 0) return std::nullopt;
    return c.value;
  }
  int write(std::uint32_t id, int value) {
    v4l2_control c{id, value};
    return call(VIDIOC_S_CTRL, &c);
  }
  // Into the control's range, then onto its grid min + k·step.
  static int quantise(double value, const v4l2_queryctrl& q) {
    const double clamped = std::clamp(value, double(q.minimum), double(q.maximum));
    const int step = std::max(1, q.step);
    long long k = std::llround((clamped - q.minimum) / step);
    long long v = q.minimum + k * step;
    if (v > q.maximum) v -= step;
    return static_cast<int>(v);
  }

  std::vector<std::uint32_t> offered_fourccs() {
    std::vector<std::uint32_t> result;
    for (std::uint32_t i = 0;; ++i) {
      v4l2_fmtdesc d{};
      d.index = i;
      d.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      if (call(VIDIOC_ENUM_FMT, &d) < 0) break;
      result.push_back(d.pixelformat);
    }
    return result;
  }
  std::vector<std::pair<int, int>> frame_sizes(std::uint32_t fourcc) {
    std::vector<std::pair<int, int>> result;
    for (std::uint32_t i = 0;; ++i) {
      v4l2_frmsizeenum s{};
      s.index = i;
      s.pixel_format = fourcc;
      if (call(VIDIOC_ENUM_FRAMESIZES, &s) < 0) break;
      if (s.type == V4L2_FRMSIZE_TYPE_DISCRETE) {
        result.emplace_back(s.discrete.width, s.discrete.height);
      } else {  // stepwise or continuous: its two ends stand for the range
        result.emplace_back(s.stepwise.min_width, s.stepwise.min_height);
        result.emplace_back(s.stepwise.max_width, s.stepwise.max_height);
        break;
      }
    }
    return result;
  }
  // Fastest first.
  std::vector<Interval> frame_intervals(std::uint32_t fourcc, int width, int height) {
    std::vector<Interval> result;
    for (std::uint32_t i = 0;; ++i) {
      v4l2_frmivalenum e{};
      e.index = i;
      e.pixel_format = fourcc;
      e.width = static_cast<std::uint32_t>(width);
      e.height = static_cast<std::uint32_t>(height);
      if (call(VIDIOC_ENUM_FRAMEINTERVALS, &e) < 0) break;
      if (e.type == V4L2_FRMIVAL_TYPE_DISCRETE) {
        result.push_back({e.discrete.numerator, e.discrete.denominator});
      } else {
        result.push_back({e.stepwise.min.numerator, e.stepwise.min.denominator});
        result.push_back({e.stepwise.max.numerator, e.stepwise.max.denominator});
        break;
      }
    }
    std::sort(result.begin(), result.end(),
              [](const Interval& a, const Interval& b) { return a.seconds() < b.seconds(); });
    return result;
  }
  // The fastest frame interval that leaves room for the exposure, else the slowest there is.
  Interval interval_for(double exposure_s) const {
    for (const Interval& interval : intervals_)
      if (interval.seconds() >= exposure_s * (1 - 1e-9)) return interval;
    return intervals_.empty() ? Interval{} : intervals_.back();
  }
  Status set_interval(Interval interval) {
    if (!interval.numerator ||
        (interval.numerator == interval_.numerator && interval.denominator == interval_.denominator))
      return {};
    const bool was_streaming = streaming_;
    if (was_streaming) stop_streaming();
    v4l2_streamparm p{};
    p.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    p.parm.capture.timeperframe = {interval.numerator, interval.denominator};
    if (int r = call(VIDIOC_S_PARM, &p); r < 0) return fail(-r, "cannot set the frame interval");
    interval_ = {p.parm.capture.timeperframe.numerator, p.parm.capture.timeperframe.denominator};
    return was_streaming ? restart_streaming() : Status{};
  }

  static Colorimetry colorimetry_of(const v4l2_pix_format& pix) {
    const auto colorspace = static_cast<v4l2_colorspace>(pix.colorspace);
    std::uint32_t encoding = pix.ycbcr_enc;
    if (encoding == V4L2_YCBCR_ENC_DEFAULT) encoding = V4L2_MAP_YCBCR_ENC_DEFAULT(colorspace);
    std::uint32_t quantization = pix.quantization;
    if (quantization == V4L2_QUANTIZATION_DEFAULT)
      quantization = V4L2_MAP_QUANTIZATION_DEFAULT(false, colorspace, encoding);
    return {encoding == V4L2_YCBCR_ENC_709 ? YcbcrMatrix::kBt709 : YcbcrMatrix::kBt601,
            quantization == V4L2_QUANTIZATION_FULL_RANGE};
  }

  Status start_streaming() {
    v4l2_requestbuffers request{};
    request.count = kV4l2BufferCount;
    request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    request.memory = V4L2_MEMORY_MMAP;
    if (int r = call(VIDIOC_REQBUFS, &request); r < 0) return fail(-r, "cannot allocate frame buffers");
    if (request.count < 2)
      return error("the driver gave " + std::to_string(request.count) + " frame buffer(s), 2 are needed");
    buffers_.resize(request.count);
    for (std::uint32_t i = 0; i < request.count; ++i) {
      v4l2_buffer b{};
      b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      b.memory = V4L2_MEMORY_MMAP;
      b.index = i;
      if (int r = call(VIDIOC_QUERYBUF, &b); r < 0) return fail(-r, "cannot query frame buffer " + std::to_string(i));
      int map_error = 0;
      void* address = io_->mmap(b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset, &map_error);
      if (!address) return fail(map_error, "cannot map frame buffer " + std::to_string(i));
      buffers_[i] = {address, b.length, false};
    }
    return restart_streaming();
  }
  Status restart_streaming() {
    for (std::uint32_t i = 0; i < buffers_.size(); ++i)
      if (int r = queue(i); r < 0) return fail(-r, "cannot queue frame buffer " + std::to_string(i));
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (int r = call(VIDIOC_STREAMON, &type); r < 0) return fail(-r, "cannot start streaming");
    streaming_ = true;
    return {};
  }
  // STREAMOFF takes every buffer back from the driver, queued or filled.
  void stop_streaming() {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (streaming_) (void)call(VIDIOC_STREAMOFF, &type);
    streaming_ = false;
    for (Buffer& b : buffers_) b.queued = false;
  }
  void release_buffers() {
    stop_streaming();
    for (Buffer& b : buffers_)
      if (b.address) io_->munmap(b.address, b.length);
    if (!buffers_.empty()) {
      v4l2_requestbuffers request{};
      request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      request.memory = V4L2_MEMORY_MMAP;
      (void)call(VIDIOC_REQBUFS, &request);  // count 0: the driver frees them
    }
    buffers_.clear();
  }
  int queue(std::uint32_t index) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = index;
    const int r = call(VIDIOC_QBUF, &b);
    if (r >= 0) buffers_[index].queued = true;
    return r;
  }

  Result<Frame> convert(const v4l2_buffer& b) {
    const std::string frame_name = "frame " + std::to_string(b.sequence);
    if (b.flags & V4L2_BUF_FLAG_ERROR) return error(frame_name + " came back damaged (V4L2_BUF_FLAG_ERROR)");
    const auto* data = static_cast<const std::uint8_t*>(buffers_[b.index].address);
    const std::size_t used = std::min<std::size_t>(b.bytesused, buffers_[b.index].length);
    Frame frame;
    frame.image = ImageRgba8(width_, height_);
    if (fourcc_ == V4L2_PIX_FMT_MJPEG) {
      if (Status s = mjpeg_to_rgba({data, used}, frame.image); !s) return error(frame_name + ": " + s.error().message);
      if (frame.image.width() != width_ || frame.image.height() != height_)
        return error(frame_name + " is " + size_name(frame.image.width(), frame.image.height()) + ", not the " +
                     size_name(width_, height_) + " configured (wrong frame size)");
    } else {
      const std::size_t expected = fourcc_ == V4L2_PIX_FMT_YUYV ? std::size_t(bytes_per_line_) * height_
                                                                : std::size_t(bytes_per_line_) * height_ * 3 / 2;
      if (used < expected)
        return error(frame_name + " has " + std::to_string(used) + " bytes, " + std::to_string(expected) +
                     " expected for " + size_name(width_, height_) + " " + fourcc_name(fourcc_) +
                     " (wrong frame size)");
      if (fourcc_ == V4L2_PIX_FMT_YUYV)
        yuyv_to_rgba(data, bytes_per_line_, colorimetry_, frame.image);
      else
        nv12_to_rgba(data, bytes_per_line_, data + std::size_t(bytes_per_line_) * height_, bytes_per_line_,
                     colorimetry_, frame.image);
    }
    frame.exposure_s = exposure_s_;
    frame.gain = gain_;
    frame.exposure_confirmed = false;
    frame.sequence = b.sequence;
    return frame;
  }

  std::shared_ptr<V4l2Io> io_;
  int fd_;
  CameraInfo info_;
  std::vector<Buffer> buffers_;
  bool streaming_ = false, vanished_ = false;
  std::uint32_t fourcc_ = 0, bytes_per_line_ = 0;
  int width_ = 0, height_ = 0;
  Colorimetry colorimetry_;
  std::vector<Interval> intervals_;
  Interval interval_;
  double exposure_s_ = 0, gain_ = 1;
};

struct Capabilities {
  bool capture = false;
  std::string card;
};
int query_capabilities(V4l2Io& io, int fd, Capabilities& out) {
  v4l2_capability cap{};
  int r;
  do r = io.ioctl(fd, VIDIOC_QUERYCAP, &cap);
  while (r == -EINTR);
  if (r < 0) return r;
  // A UVC camera also has metadata nodes; only the node that streams video counts.
  const std::uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  out.capture = (caps & V4L2_CAP_VIDEO_CAPTURE) && (caps & V4L2_CAP_STREAMING);
  out.card.assign(reinterpret_cast<const char*>(cap.card),
                  strnlen(reinterpret_cast<const char*>(cap.card), sizeof cap.card));
  return 0;
}

std::string without_prefix(const std::string& id) {
  return id.rfind("v4l2:", 0) == 0 ? id.substr(5) : id;
}

}  // namespace

std::vector<CameraInfo> list_v4l2_cameras(V4l2Io& io) {
  std::vector<CameraInfo> result;
  for (const std::string& path : io.device_paths()) {
    const int fd = io.open(path, O_RDWR | O_NONBLOCK);
    if (fd < 0) continue;  // gone, or not ours to open: not a camera we can use
    Capabilities caps;
    if (query_capabilities(io, fd, caps) >= 0 && caps.capture) result.push_back({"v4l2:" + path, caps.card, "v4l2"});
    io.close(fd);
  }
  return result;
}

Result<std::unique_ptr<Camera>> open_v4l2_camera(std::shared_ptr<V4l2Io> io, const std::string& device_path) {
  const std::string path = without_prefix(device_path);
  const std::string id = "v4l2:" + path;
  const int fd = io->open(path, O_RDWR | O_NONBLOCK);
  if (fd < 0) return error_at(id, describe(-fd));
  Capabilities caps;
  if (int r = query_capabilities(*io, fd, caps); r < 0 || !caps.capture) {
    io->close(fd);
    if (r == -ENODEV) return error_at(id, describe(ENODEV));
    return error_at(id, r < 0 ? "not a V4L2 device" : "not a video capture device with streaming");
  }
  return std::unique_ptr<Camera>(new V4l2Camera(io, fd, {id, caps.card, "v4l2"}));
}

std::vector<CameraInfo> list_v4l2_cameras() {
  return list_v4l2_cameras(*kernel_v4l2_io());
}
Result<std::unique_ptr<Camera>> open_v4l2_camera(const std::string& device_path) {
  return open_v4l2_camera(kernel_v4l2_io(), device_path);
}

}  // namespace urushi::capture
