// Both sides of the llvmpipe worker process (see llvmpipe_worker.h). The parent forks and immediately execs,
// so the worker starts clean (no threads or GL state inherited); the worker moves its reply channel off fd 1
// and points fd 1 at stderr, so that nothing Mesa prints can corrupt the protocol.
#include "tools/llvmpipe/llvmpipe_worker.h"

#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>

#include "core/render/makie_pass.h"
#include "tools/llvmpipe/gl_reference.h"

namespace urushi::llvmpipe {
namespace {

enum Op : std::int32_t { kQuit = 0, kConfigure = 1, kFrames = 2 };

struct Request {
  std::int32_t op = kQuit;
  BenchConfig config;
  std::int32_t count = 0;
};

struct ConfigureReply {
  std::int32_t ok = 0;
  std::int32_t threads = 0;
  char text[256] = {};  // the renderer, or the error
};

struct FramesReply {
  std::int32_t ok = 0;
  std::int32_t count = 0;
  double cpu_ms = 0;  // followed by `count` doubles
};

bool write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool read_all(int fd, void* data, std::size_t size) {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    ssize_t n = ::read(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

double now_ms(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

int count_threads() {
  std::error_code ec;
  int n = 0;
  for (auto it = std::filesystem::directory_iterator("/proc/self/task", ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
    ++n;
  return n;
}

void copy_text(char (&dst)[256], const std::string& src) {
  std::snprintf(dst, sizeof dst, "%s", src.c_str());
}

// The worker's state: one scene and one context, rebuilt when the configuration changes.
struct WorkerState {
  std::unique_ptr<GlReference> gl;
  std::unique_ptr<MakiePass> scene;
  BenchConfig config{};
  bool has_scene = false;

  Status configure(const BenchConfig& c) {
    bool same_scene =
        has_scene && c.width == config.width && c.height == config.height && c.texture_size == config.texture_size;
    if (!same_scene) {
      if (gl) gl->forget_textures();
      scene = std::make_unique<MakiePass>();
      MakiePassOptions o;
      o.width = c.width;
      o.height = c.height;
      o.texture_size = c.texture_size;
      if (Status s = prepare_makie_pass(o, *scene); !s) return s;
      if (!gl) {
        auto created = GlReference::create(c.width, c.height);
        if (!created) return created.error();
        gl = std::move(*created);
      } else if (Status s = gl->resize(c.width, c.height); !s) {
        return s;
      }
    }
    for (TextureUnit& unit : scene->state.units)
      if (unit.texture) unit.filter = static_cast<Filter>(c.filter);
    scene->state.units[0].max_anisotropy = c.anisotropy;  // the makie texture's unit, as in prepare_makie_pass
    config = c;
    has_scene = true;
    return {};
  }

  Status draw() {
    VertexArrays a;
    a.positions = scene->mesh.positions;
    a.normals = scene->mesh.normals;
    a.uvs = scene->mesh.uvs;
    a.triangles = scene->mesh.triangles;
    return gl->draw(a, scene->state, scene->background, config.samples);
  }
};

}  // namespace

void tune_malloc_for_frames() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest allowed value
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

Result<Worker> Worker::start(const std::string& executable, int lp_threads, bool tune_malloc) {
  int down[2], up[2];
  if (pipe(down) != 0) return Error{std::string("pipe: ") + std::strerror(errno)};
  if (pipe(up) != 0) return Error{std::string("pipe: ") + std::strerror(errno)};
  std::signal(SIGPIPE, SIG_IGN);  // a dead worker shows up as a failed write, not a signal
  const std::string threads = std::to_string(lp_threads);
  pid_t pid = fork();
  if (pid < 0) return Error{std::string("fork: ") + std::strerror(errno)};
  if (pid == 0) {
    dup2(down[0], 0);
    dup2(up[1], 1);
    close(down[0]);
    close(down[1]);
    close(up[0]);
    close(up[1]);
    setenv("LP_NUM_THREADS", threads.c_str(), 1);
    execl(executable.c_str(), executable.c_str(), "--worker", tune_malloc ? "tuned-malloc" : "default-malloc",
          static_cast<char*>(nullptr));
    std::fprintf(stderr, "urushi-bench-llvmpipe: cannot run %s: %s\n", executable.c_str(), std::strerror(errno));
    _exit(127);
  }
  close(down[0]);
  close(up[1]);
  Worker w;
  w.lp_threads_ = lp_threads;
  w.pid_ = pid;
  w.to_child_ = down[1];
  w.from_child_ = up[0];
  return w;
}

Worker::Worker(Worker&& o) noexcept
    : lp_threads_(o.lp_threads_), pid_(o.pid_), to_child_(o.to_child_), from_child_(o.from_child_) {
  o.pid_ = -1;
  o.to_child_ = o.from_child_ = -1;
}

Worker::~Worker() {
  if (pid_ < 0) return;
  Request quit;
  write_all(to_child_, &quit, sizeof quit);
  close(to_child_);
  close(from_child_);
  int status = 0;
  waitpid(pid_, &status, 0);
}

Status Worker::send(const void* data, std::size_t size) {
  if (!write_all(to_child_, data, size))
    return Error{"llvmpipe worker (LP_NUM_THREADS=" + std::to_string(lp_threads_) + ") is gone"};
  return {};
}

Status Worker::receive(void* data, std::size_t size) {
  if (!read_all(from_child_, data, size))
    return Error{"llvmpipe worker (LP_NUM_THREADS=" + std::to_string(lp_threads_) + ") stopped answering"};
  return {};
}

Result<WorkerStatus> Worker::configure(const BenchConfig& config, int warmup_frames) {
  Request r;
  r.op = kConfigure;
  r.config = config;
  r.count = warmup_frames;
  if (Status s = send(&r, sizeof r); !s) return s.error();
  ConfigureReply reply;
  if (Status s = receive(&reply, sizeof reply); !s) return s.error();
  if (!reply.ok) return Error{std::string("llvmpipe worker: ") + reply.text};
  return WorkerStatus{reply.text, reply.threads};
}

Result<FrameTimes> Worker::frames(int count) {
  Request r;
  r.op = kFrames;
  r.count = count;
  if (Status s = send(&r, sizeof r); !s) return s.error();
  FramesReply reply;
  if (Status s = receive(&reply, sizeof reply); !s) return s.error();
  if (!reply.ok) return Error{"llvmpipe worker: a draw failed"};
  FrameTimes times;
  times.cpu_ms = reply.cpu_ms;
  times.ms.resize(static_cast<std::size_t>(reply.count));
  if (Status s = receive(times.ms.data(), times.ms.size() * sizeof(double)); !s) return s.error();
  return times;
}

int run_worker(bool tune_malloc) {
  if (tune_malloc) tune_malloc_for_frames();
  const int out = dup(1);
  dup2(2, 1);
  WorkerState state;
  for (;;) {
    Request r;
    if (!read_all(0, &r, sizeof r) || r.op == kQuit) return 0;
    if (r.op == kConfigure) {
      ConfigureReply reply;
      Status s = state.configure(r.config);
      for (int i = 0; s && i < r.count; ++i) s = state.draw();
      if (s) {
        reply.ok = 1;
        reply.threads = count_threads();
        copy_text(reply.text, state.gl->renderer());
      } else {
        copy_text(reply.text, s.error().message);
      }
      if (!write_all(out, &reply, sizeof reply)) return 1;
    } else if (r.op == kFrames) {
      FramesReply reply;
      std::vector<double> ms;
      bool ok = state.has_scene;
      const double cpu0 = now_ms(CLOCK_PROCESS_CPUTIME_ID);
      for (int i = 0; ok && i < r.count; ++i) {
        const double t0 = now_ms(CLOCK_MONOTONIC);
        ok = static_cast<bool>(state.draw());
        ms.push_back(now_ms(CLOCK_MONOTONIC) - t0);
      }
      reply.cpu_ms = now_ms(CLOCK_PROCESS_CPUTIME_ID) - cpu0;
      reply.ok = ok;
      reply.count = ok ? static_cast<std::int32_t>(ms.size()) : 0;
      if (!write_all(out, &reply, sizeof reply)) return 1;
      if (ok && !write_all(out, ms.data(), ms.size() * sizeof(double))) return 1;
    }
  }
}

}  // namespace urushi::llvmpipe
