#include "core/base/thread_pool.h"

#include <algorithm>
#include <cassert>
#include <chrono>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace urushi {
namespace {

// Longer than the gap between the loops of one frame, far shorter than the gap between frames.
constexpr std::chrono::microseconds kSpinTime{100};

inline void relax() {
#if defined(__SSE2__)
  _mm_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// Polls `ready` for up to kSpinTime; whether it became true.
template <typename Ready>
bool spin_until(Ready ready) {
  const auto until = std::chrono::steady_clock::now() + kSpinTime;
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (ready()) return true;
      relax();
    }
    if (std::chrono::steady_clock::now() > until) return ready();
  }
}

}  // namespace

ThreadPool::ThreadPool(unsigned threads) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  for (unsigned i = 1; i < threads; ++i) workers_.emplace_back([this, i] { work(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_.store(true);
  }
  wake_.notify_all();
  for (auto& worker : workers_) worker.join();
}

void ThreadPool::parallel_for(std::size_t count, const std::function<void(std::size_t, unsigned)>& body) {
  if (count == 0) return;
  if (workers_.empty() || count == 1) {
    for (std::size_t i = 0; i < count; ++i) body(i, 0);
    return;
  }
  assert(count < (std::size_t{1} << 32) && !running_.exchange(true) && "parallel_for is not reentrant");
  body_ = &body;
  finished_.store(0, std::memory_order_relaxed);
  ticket_.store(ticket(0, static_cast<std::uint32_t>(count)));  // publishes body_ (seq_cst)
  // A worker that is falling asleep either sees the ticket or is counted here and woken (both seq_cst).
  if (sleepers_.load() > 0) {
    std::lock_guard lock(mutex_);
    wake_.notify_all();
  }
  drain(0);
  if (!spin_until([&] { return finished_.load(std::memory_order_acquire) == count; })) {
    std::unique_lock lock(mutex_);
    caller_asleep_.store(true);
    done_.wait(lock, [&] { return finished_.load() == count; });
    caller_asleep_.store(false);
  }
  assert(running_.exchange(false));
}

void ThreadPool::drain(unsigned worker) {
  std::uint64_t t = ticket_.load(std::memory_order_acquire);
  while (has_work(t)) {
    if (!ticket_.compare_exchange_weak(t, t + (std::uint64_t{1} << 32), std::memory_order_acquire)) continue;
    (*body_)(static_cast<std::size_t>(t >> 32), worker);
    const std::size_t done = finished_.fetch_add(1) + 1;  // seq_cst: ordered before the load below
    if (done == (t & 0xFFFFFFFFu) && caller_asleep_.load()) {
      std::lock_guard lock(mutex_);
      done_.notify_all();
    }
    t = ticket_.load(std::memory_order_acquire);
  }
}

void ThreadPool::work(unsigned worker) {
  for (;;) {
    if (!spin_until([&] { return has_work(ticket_.load(std::memory_order_relaxed)); })) {
      std::unique_lock lock(mutex_);
      sleepers_.fetch_add(1);
      wake_.wait(lock, [&] { return stopping_.load() || has_work(ticket_.load()); });
      sleepers_.fetch_sub(1);
    }
    if (stopping_.load()) return;
    drain(worker);
  }
}

}  // namespace urushi
