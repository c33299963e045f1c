// The headless presenter: the do-nothing backend that lets the kiosk run whole in CI, in previews and in video
// recordings. Each frame becomes DIR/frame_NNNNNN.png, written atomically by write_png, so a reader polling the
// folder (a video encoder, a test) never sees half a picture.
#include <cstdio>
#include <system_error>

#include "core/image/png.h"
#include "platform/present/presenter.h"

namespace urushi {
namespace {

class HeadlessPresenter final : public Presenter {
 public:
  HeadlessPresenter(std::filesystem::path folder, glm::ivec2 size) : folder_(std::move(folder)), size_(size) {}

  glm::ivec2 size() const override { return size_; }

  Status present(const ImageRgba8& frame) override {
    const std::filesystem::path path = folder_ / frame_name(next_);
    if (frame.width() != size_.x || frame.height() != size_.y)
      return error_at(path.string(), "the frame is " + std::to_string(frame.width()) + "x" +
                                         std::to_string(frame.height()) + ", the headless output is " +
                                         std::to_string(size_.x) + "x" + std::to_string(size_.y));
    // Alpha is data in urushi's frames (the makie pass leaves the metal coverage there), never transparency:
    // the PNG shows what a window would show.
    if (Status written = write_png(path, opaque(frame)); !written) return written;
    ++next_;  // only after success, so a failed frame leaves no gap in the numbering
    return {};
  }

  std::vector<InputEvent> poll(double) override { return {}; }

 private:
  static std::string frame_name(long long index) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06lld.png", index);
    return name;
  }

  std::filesystem::path folder_;
  glm::ivec2 size_;
  long long next_ = 0;
};

}  // namespace

Result<std::unique_ptr<Presenter>> open_headless_presenter(const std::filesystem::path& folder, glm::ivec2 size) {
  if (Status valid = check_image_size(folder.string(), size.x, size.y); !valid) return valid.error();
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) return error_at(folder.string(), "cannot create the output folder: " + error.message());
  if (!std::filesystem::is_directory(folder, error))
    return error_at(folder.string(), "the output path exists and is not a folder");
  return std::unique_ptr<Presenter>(std::make_unique<HeadlessPresenter>(folder, size));
}

}  // namespace urushi
