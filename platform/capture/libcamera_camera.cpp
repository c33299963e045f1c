// The libcamera backend (Raspberry Pi class cameras). Written against Debian 12's libcamera 0.0.3; later API
// changes are guarded by version checks: ExposureTimeMode/AnalogueGainMode (0.5) must be set to manual besides
// AeEnable = false, and CameraConfiguration::transform gave way to orientation (0.2).
//
// libcamera allows one CameraManager per process, so every camera shares one, started on first use and stopped
// with the last camera. Requests complete on libcamera's own thread: the completion handler only moves the
// request to a queue under a mutex, and capture() waits on it, converts the buffer and re-queues the request with
// the current controls — so a change of exposure reaches the sensor a few requests late, as queue_depth() says,
// and the frame's metadata (ExposureTime, AnalogueGain) tells which setting it really carries.
#include <libcamera/libcamera.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>

#include "platform/capture/camera.h"
#include "platform/capture/libcamera_backend.h"
#include "platform/capture/libcamera_controls.h"

namespace urushi::capture {
namespace {

namespace lc = libcamera;
namespace ctl = libcamera_controls;

#define URUSHI_LIBCAMERA_AT_LEAST(major, minor) \
  (LIBCAMERA_VERSION_MAJOR > (major) || (LIBCAMERA_VERSION_MAJOR == (major) && LIBCAMERA_VERSION_MINOR >= (minor)))

std::mutex manager_mutex;
std::weak_ptr<lc::CameraManager> shared_manager;

Result<std::shared_ptr<lc::CameraManager>> manager() {
  std::lock_guard lock(manager_mutex);
  if (auto m = shared_manager.lock()) return m;
  // libcamera logs its warnings (no IPA module, …) to stderr; urushi reports problems as one line itself.
  lc::logSetTarget(lc::LoggingTargetNone);
  auto m = std::shared_ptr<lc::CameraManager>(new lc::CameraManager, [](lc::CameraManager* p) {
    p->stop();
    delete p;
  });
  if (int r = m->start(); r < 0)
    return Error{"libcamera: the camera manager did not start: " + std::string(std::strerror(-r))};
  shared_manager = m;
  return m;
}

std::string name_of(const std::shared_ptr<lc::Camera>& camera) {
  if (auto model = camera->properties().get(lc::properties::Model)) return *model;
  return camera->id();
}

class LibcameraCamera final : public Camera {
 public:
  LibcameraCamera(std::shared_ptr<lc::CameraManager> manager, std::shared_ptr<lc::Camera> camera)
      : manager_(std::move(manager)), camera_(std::move(camera)) {
    info_ = {"libcamera:" + camera_->id(), name_of(camera_), "libcamera"};
    camera_->requestCompleted.connect(this, &LibcameraCamera::completed);
  }

  ~LibcameraCamera() override {
    if (started_) camera_->stop();
    camera_->requestCompleted.disconnect(this, &LibcameraCamera::completed);
    requests_.clear();
    allocator_.reset();
    camera_->release();
  }

  const CameraInfo& info() const override { return info_; }

  std::vector<FrameFormat> formats() override {
    std::vector<FrameFormat> out;
    auto config = camera_->generateConfiguration({lc::StreamRole::StillCapture});
    if (!config || config->empty()) return out;
    const lc::StreamFormats& formats = config->at(0).formats();
    for (const lc::PixelFormat& f : formats.pixelformats())
      for (const lc::Size& s : formats.sizes(f))
        out.push_back({f.toString(), static_cast<int>(s.width), static_cast<int>(s.height), {}});
    return out;
  }

  std::vector<ControlRange> controls() override {
    std::vector<ControlRange> out;
    const lc::ControlInfoMap& map = camera_->controls();
    if (auto it = map.find(&lc::controls::ExposureTime); it != map.end())
      out.push_back({"exposure_s", it->second.min().get<int32_t>() * 1e-6, it->second.max().get<int32_t>() * 1e-6, 1e-6,
                     exposure_s_});
    if (auto it = map.find(&lc::controls::AnalogueGain); it != map.end())
      out.push_back({"gain", it->second.min().get<float>(), it->second.max().get<float>(), 0, gain_});
    return out;
  }

  Status configure(const FrameFormat& format) override {
    if (started_) return error_at(info_.id, "already configured");
    const lc::PixelFormat pixel = lc::PixelFormat::fromString(format.fourcc);
    if (!ctl::convertible(pixel))
      return error_at(info_.id, "format " + format.fourcc +
                                    " is not one urushi's libcamera backend converts "
                                    "(BGR888, RGB888, XBGR8888, XRGB8888)");
    config_ = camera_->generateConfiguration({lc::StreamRole::StillCapture});
    if (!config_ || config_->empty()) return error_at(info_.id, "offers no still-capture configuration");
    lc::StreamConfiguration& stream = config_->at(0);
    stream.pixelFormat = pixel;
    stream.size = lc::Size(static_cast<unsigned>(format.width), static_cast<unsigned>(format.height));
    stream.bufferCount = std::max(stream.bufferCount, 2u);
#if URUSHI_LIBCAMERA_AT_LEAST(0, 2)
    config_->orientation = lc::Orientation::Rotate0;
#else
    config_->transform = lc::Transform::Identity;
#endif
    if (config_->validate() != lc::CameraConfiguration::Valid || stream.pixelFormat != pixel ||
        stream.size.width != static_cast<unsigned>(format.width) ||
        stream.size.height != static_cast<unsigned>(format.height))
      return error_at(info_.id, "format " + format.fourcc + " " + std::to_string(format.width) + "x" +
                                    std::to_string(format.height) + " not offered (it suggests " + stream.toString() +
                                    ")");
    if (int r = camera_->configure(config_.get()); r < 0) return errno_error("configure", r);
    allocator_ = std::make_unique<lc::FrameBufferAllocator>(camera_);
    if (int r = allocator_->allocate(stream.stream()); r < 0) return errno_error("allocate buffers", r);
    for (const std::unique_ptr<lc::FrameBuffer>& buffer : allocator_->buffers(stream.stream())) {
      std::unique_ptr<lc::Request> request = camera_->createRequest();
      if (!request) return error_at(info_.id, "cannot create a request");
      if (int r = request->addBuffer(stream.stream(), buffer.get()); r < 0) return errno_error("add a buffer", r);
      requests_.push_back(std::move(request));
    }
    if (int r = camera_->start(); r < 0) return errno_error("start", r);
    started_ = true;
    for (auto& request : requests_)
      if (int r = queue(request.get()); r < 0) return errno_error("queue a request", r);
    return {};
  }

  Result<ExposureSetting> set_exposure(double exposure_s, double gain) override {
    auto accepted = ctl::accept_exposure(camera_->controls(), exposure_s, gain, info_.id);
    if (!accepted) return accepted.error();
    std::lock_guard lock(mutex_);
    exposure_s_ = accepted->exposure_s;
    gain_ = accepted->gain;
    return *accepted;
  }

  Result<Frame> capture(double timeout_s) override {
    if (!started_) return error_at(info_.id, "capture before configure");
    lc::Request* request = nullptr;
    {
      std::unique_lock lock(mutex_);
      if (!done_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return !completed_.empty(); }))
        return error_at(info_.id, "no frame within " + std::to_string(timeout_s) + " s (camera unplugged?)");
      request = completed_.front();
      completed_.pop_front();
    }
    if (request->status() == lc::Request::RequestCancelled) return error_at(info_.id, "the camera vanished");
    Frame frame;
    double requested_s, requested_gain;
    {
      std::lock_guard lock(mutex_);
      requested_s = exposure_s_;
      requested_gain = gain_;
    }
    const ctl::ReadBack read = ctl::read_metadata(request->metadata(), requested_s, requested_gain);
    frame.exposure_s = read.exposure_s;
    frame.gain = read.gain;
    frame.exposure_confirmed = read.confirmed;
    const lc::FrameBuffer& buffer = *request->buffers().begin()->second;
    frame.sequence = buffer.metadata().sequence;
    const bool damaged = buffer.metadata().status != lc::FrameMetadata::FrameSuccess;
    auto image =
        damaged ? Result<ImageRgba8>(error_at(info_.id, "the camera returned a damaged frame")) : convert(buffer);
    request->reuse(lc::Request::ReuseBuffers);
    if (int r = queue(request); r < 0) return errno_error("re-queue a request", r);
    if (!image) return image.error();
    frame.image = std::move(*image);
    return frame;
  }

  int queue_depth() const override {
    return static_cast<int>(requests_.size());
  }

 private:
  Error errno_error(const std::string& what, int r) const {
    return error_at(info_.id, "cannot " + what + ": " + std::strerror(-r));
  }

  int queue(lc::Request* request) {
    {
      std::lock_guard lock(mutex_);
      ctl::set_manual_controls(request->controls(), exposure_s_, gain_);
    }
    return camera_->queueRequest(request);
  }

  void completed(lc::Request* request) {
    {
      std::lock_guard lock(mutex_);
      completed_.push_back(request);
    }
    done_.notify_one();
  }

  Result<ImageRgba8> convert(const lc::FrameBuffer& buffer) const {
    const lc::StreamConfiguration& stream = config_->at(0);
    const lc::FrameBuffer::Plane& plane = buffer.planes()[0];
    const std::size_t length = plane.offset + plane.length;
    void* map = mmap(nullptr, length, PROT_READ, MAP_SHARED, plane.fd.get(), 0);
    if (map == MAP_FAILED) return error_at(info_.id, std::string("cannot map a frame: ") + std::strerror(errno));
    auto image = ctl::frame_to_image(static_cast<const std::uint8_t*>(map) + plane.offset, plane.length,
                                     static_cast<int>(stream.size.width), static_cast<int>(stream.size.height),
                                     static_cast<int>(stream.stride), stream.pixelFormat, info_.id);
    munmap(map, length);
    return image;
  }

  std::shared_ptr<lc::CameraManager> manager_;
  std::shared_ptr<lc::Camera> camera_;
  CameraInfo info_;
  std::unique_ptr<lc::CameraConfiguration> config_;
  std::unique_ptr<lc::FrameBufferAllocator> allocator_;
  std::vector<std::unique_ptr<lc::Request>> requests_;
  bool started_ = false;
  std::mutex mutex_;
  std::condition_variable done_;
  std::deque<lc::Request*> completed_;
  double exposure_s_ = 0, gain_ = 1;
};

}  // namespace

bool libcamera_built() {
  return true;
}

std::string libcamera_version() {
  return lc::CameraManager::version();
}

Result<std::vector<CameraInfo>> list_libcamera_cameras_checked() {
  auto m = manager();
  if (!m) return m.error();
  std::vector<CameraInfo> out;
  for (const auto& camera : (*m)->cameras()) out.push_back({"libcamera:" + camera->id(), name_of(camera), "libcamera"});
  return out;
}

std::vector<CameraInfo> list_libcamera_cameras() {
  auto list = list_libcamera_cameras_checked();
  return list ? *list : std::vector<CameraInfo>{};
}

Result<std::unique_ptr<Camera>> open_libcamera_camera(const std::string& camera_id) {
  const std::string id = "libcamera:" + camera_id;
  auto m = manager();
  if (!m) return error_at(id, m.error().message);
  std::shared_ptr<lc::Camera> camera = (*m)->get(camera_id);
  if (!camera) {
    const std::size_t n = (*m)->cameras().size();
    return error_at(id, "no such camera (libcamera sees " +
                            (n == 0 ? std::string("no camera") : std::to_string(n) + " other cameras") + ")");
  }
  if (int r = camera->acquire(); r < 0)
    return error_at(id, r == -EBUSY ? "busy: another program is using the camera" : std::strerror(-r));
  return std::unique_ptr<Camera>(std::make_unique<LibcameraCamera>(*m, std::move(camera)));
}

}  // namespace urushi::capture
