// The fixture source (issue 6): a folder holding a core/hdr bracket sidecar ("urushi-bracket 1") and its shots,
// served as a camera, so that the whole capture flow — bracketing, saving, merging, the makie texture — runs and
// is tested without hardware. It behaves like a real camera where the flow must cope with one:
//  - set_exposure picks the shot nearest the request (in stops), clamped to the folder's range, and reports that
//    shot's exposure as the accepted setting (as a device quantises to its steps);
//  - after every change the next `stale_frames` frames still show the previous exposure, as frames already in a
//    driver's queue do; queue_depth() says so;
//  - with `metadata` the frames carry the exposure they were taken with (libcamera's request metadata), without
//    it only the last accepted setting (a UVC camera);
//  - `vanish_after` frames in, the camera is gone: every later call fails, as an unplugged camera's does.
// Options come in the camera id after the folder: "fixture:DIR?stale=2&metadata=0&vanish=5".
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "core/base/result.h"
#include "platform/capture/camera.h"

namespace urushi::capture {

struct FixtureOptions {
  int stale_frames = 2;   // frames showing the previous exposure after each set_exposure
  bool metadata = false;  // frames report their own exposure (exposure_confirmed)
  int vanish_after = -1;  // frames served before the camera disappears; < 0: never
};

// "DIR?stale=N&metadata=0|1&vanish=N" → the folder and its options; errors name the id and the bad option.
Result<std::pair<std::filesystem::path, FixtureOptions>> parse_fixture_id(const std::string& id);

Result<std::unique_ptr<Camera>> open_fixture_camera(const std::filesystem::path& folder, const FixtureOptions& options);

}  // namespace urushi::capture
