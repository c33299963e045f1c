// llvmpipe in a child process, for the speed comparison. llvmpipe reads LP_NUM_THREADS once per process (when
// OSMesa creates its screen with the first context), so each thread count needs its own process. The
// benchmark starts one worker per thread count by re-executing itself (/proc/self/exe --worker) with
// LP_NUM_THREADS set, and keeps it alive for the whole run: the worker holds its OSMesa context and the
// uploaded textures, renders frames on request and sends back their times, so that the parent can alternate
// urushi and llvmpipe frames.
//
// The protocol is fixed-size binary records over the child's stdin and stdout (same machine, same binary).
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/base/result.h"

namespace urushi::llvmpipe {

// One configuration of the makie bowl: prepare_makie_pass's defaults with this size, filter, texture size and
// the makie texture's maximum anisotropy.
struct BenchConfig {
  std::int32_t width = 1280, height = 720;
  std::int32_t filter = 2;  // urushi::Filter as an integer
  std::int32_t texture_size = 1024;
  std::int32_t samples = 1;  // 4: into a 4-sample framebuffer object, resolved by glBlitFramebuffer each frame
  std::int32_t anisotropy = 1;
};

struct WorkerStatus {
  std::string renderer;     // GL_RENDERER, GL_VERSION
  int process_threads = 0;  // threads in the worker after its first draw (/proc/self/task)
};

struct FrameTimes {
  std::vector<double> ms;  // wall time per frame: glClear + draw + glFinish
  double cpu_ms = 0;       // CPU time of the whole worker process over those frames (all threads)
};

class Worker {
 public:
  // Starts `executable --worker` with LP_NUM_THREADS = lp_threads; `tune_malloc` is passed on to
  // run_worker().
  static Result<Worker> start(const std::string& executable, int lp_threads, bool tune_malloc);
  Worker(Worker&& other) noexcept;
  Worker& operator=(Worker&&) = delete;
  Worker(const Worker&) = delete;
  ~Worker();  // asks the worker to quit and waits for it

  int lp_threads() const { return lp_threads_; }
  // Prepares the scene, uploads it and draws it a few times (llvmpipe compiles its shaders on first use).
  Result<WorkerStatus> configure(const BenchConfig& config, int warmup_frames);
  Result<FrameTimes> frames(int count);

 private:
  Worker() = default;
  Status send(const void* data, std::size_t size);
  Status receive(void* data, std::size_t size);

  int lp_threads_ = 0;
  pid_t pid_ = -1;
  int to_child_ = -1, from_child_ = -1;
};

// The worker's side: serves requests on stdin/stdout until told to quit. Returns the process's exit code.
int run_worker(bool tune_malloc);

// Keeps glibc from returning large freed blocks to the kernel. llvmpipe mallocs and frees several megabytes
// per frame; by default glibc unmaps them, and every frame page-faults them back in, which on a virtual
// machine costs up to half of llvmpipe's frame time. The benchmark gives both renderers this setting (urushi
// keeps its buffers between frames and is hardly affected).
void tune_malloc_for_frames();

}  // namespace urushi::llvmpipe
