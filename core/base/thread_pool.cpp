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

ThreadPool::ThreadPool(unsigned threads)
    : shares_(threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : threads) {
  threads = static_cast<unsigned>(shares_.size());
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
  loop_count_.store(count, std::memory_order_relaxed);
  const std::size_t threads = shares_.size();
  for (std::size_t w = 0; w < threads; ++w)  // each store publishes body_ (seq_cst)
    shares_[w].range.store(
        range(static_cast<std::uint32_t>(count * w / threads), static_cast<std::uint32_t>(count * (w + 1) / threads)));
  // A worker that is falling asleep either sees a share's work or is counted here and woken (both seq_cst).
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

bool ThreadPool::any_work(std::memory_order order) const {
  for (const Share& share : shares_)
    if (has_work(share.range.load(order))) return true;
  return false;
}

bool ThreadPool::claim(unsigned worker, std::size_t& item) {
  std::atomic<std::uint64_t>& own = shares_[worker].range;
  for (std::uint64_t r = own.load(std::memory_order_acquire); has_work(r);) {
    if (own.compare_exchange_weak(r, r + (std::uint64_t{1} << 32), std::memory_order_acquire)) {
      item = static_cast<std::size_t>(r >> 32);
      return true;
    }
  }
  const std::size_t threads = shares_.size();
  for (std::size_t k = 1; k < threads; ++k) {
    std::atomic<std::uint64_t>& other = shares_[(worker + k) % threads].range;
    for (std::uint64_t r = other.load(std::memory_order_acquire); has_work(r);) {
      if (other.compare_exchange_weak(r, r - 1, std::memory_order_acquire)) {
        item = static_cast<std::size_t>((r & 0xFFFFFFFFu) - 1);
        return true;
      }
    }
  }
  return false;
}

void ThreadPool::drain(unsigned worker) {
  // A claim on a share that holds work is a claim on the current loop: the shares of a loop that has returned
  // are all empty, and body_ is written before the shares of the next.
  for (std::size_t item; claim(worker, item);) {
    (*body_)(item, worker);
    const std::size_t done = finished_.fetch_add(1) + 1;  // seq_cst: ordered before the load below
    if (caller_asleep_.load() && done == loop_count_.load(std::memory_order_relaxed)) {
      std::lock_guard lock(mutex_);
      done_.notify_all();
    }
  }
}

void ThreadPool::work(unsigned worker) {
  for (;;) {
    if (!spin_until([&] { return any_work(std::memory_order_relaxed); })) {
      std::unique_lock lock(mutex_);
      sleepers_.fetch_add(1);
      wake_.wait(lock, [&] { return stopping_.load() || any_work(std::memory_order_seq_cst); });
      sleepers_.fetch_sub(1);
    }
    if (stopping_.load()) return;
    drain(worker);
  }
}

}  // namespace urushi
