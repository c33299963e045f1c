// A fixed set of worker threads that run index-parallel loops. Work items are handed out dynamically, so which
// thread runs an item varies from run to run; callers keep results deterministic by making every item write only
// its own outputs (a tile, a range of vertices) and never depend on the order in which items finish.
//
// A frame is a handful of short loops (vertices, setup, tiles, tone mapping) a few milliseconds long in all, so
// handing out items and waking threads must cost microseconds, not the tens a futex round trip takes on a VM:
// items are claimed from one atomic word, and an idle worker polls for 100 µs (kSpinTime) before it sleeps, so that
// the next loop of the same frame finds it awake. Between frames it sleeps.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace urushi {

class ThreadPool {
 public:
  // `threads` counts the calling thread too; 0 means one per hardware thread. 1 runs everything inline.
  explicit ThreadPool(unsigned threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  unsigned size() const { return static_cast<unsigned>(workers_.size()) + 1; }

  // Calls body(item, worker) for every item in [0, count) and returns when all are done. `worker` is in
  // [0, size()) and identifies the thread, for per-thread scratch memory. Not reentrant; count < 2^32.
  void parallel_for(std::size_t count, const std::function<void(std::size_t item, unsigned worker)>& body);

 private:
  // The loop's next unclaimed item (high half) and its item count (low half), in one word so that claiming an
  // item (a compare-and-swap) can never take one of a loop that is not the current one.
  static std::uint64_t ticket(std::uint32_t next, std::uint32_t count) {
    return (std::uint64_t{next} << 32) | count;
  }
  static bool has_work(std::uint64_t t) { return (t >> 32) < (t & 0xFFFFFFFFu); }

  void work(unsigned worker);
  void drain(unsigned worker);

  std::vector<std::thread> workers_;
  // Written before the loop's ticket is published and not again until every item has finished, so a thread that
  // has claimed an item reads the body of that item's loop.
  const std::function<void(std::size_t, unsigned)>* body_ = nullptr;
  alignas(64) std::atomic<std::uint64_t> ticket_{0};
  alignas(64) std::atomic<std::size_t> finished_{0};
  std::atomic<unsigned> sleepers_{0};     // workers asleep or about to be, on wake_
  std::atomic<bool> caller_asleep_{false};
  std::atomic<bool> stopping_{false};
  std::atomic<bool> running_{false};  // a loop is in progress (checked in debug builds: not reentrant)
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
};

}  // namespace urushi
