// A fixed set of worker threads that run index-parallel loops. Which thread runs an item varies from run to
// run; callers keep results deterministic by making every item write only its own outputs (a tile, a range of
// vertices) and never depend on the order in which items finish.
//
// A frame is a handful of short loops (vertices, setup, tiles, tone mapping) a few milliseconds long in all,
// so handing out items and waking threads must cost microseconds, not the tens a futex round trip takes on a
// VM: items are claimed from atomic words, and an idle worker polls for 100 µs (kSpinTime) before it sleeps,
// so that the next loop of the same frame finds it awake. Between frames it sleeps.
//
// Each worker owns a contiguous share of every loop — worker w the w-th of size() equal ranges — and takes
// its items from the front; one that runs out steals from the back of another's. Consecutive loops over the
// same data in the same order (a mesh's vertices, then its triangles; a picture's bands, then its tiles) thus
// mostly find their inputs in the cache of the core that wrote them rather than in another core's: with items
// handed out first come first served, setup read half its vertices across cores and did not scale past one
// thread.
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
  // A worker's share of the current loop: its next unclaimed item (high half) and one past its last (low
  // half), in one word, so that one compare-and-swap claims an item from either end.
  struct alignas(64) Share {
    std::atomic<std::uint64_t> range{0};
  };
  static std::uint64_t range(std::uint32_t next, std::uint32_t end) { return (std::uint64_t{next} << 32) | end; }
  static bool has_work(std::uint64_t r) { return (r >> 32) < (r & 0xFFFFFFFFu); }
  bool any_work(std::memory_order order) const;
  // Claims an item: from the front of `worker`'s share, else from the back of another's; false when none is
  // left.
  bool claim(unsigned worker, std::size_t& item);

  void work(unsigned worker);
  void drain(unsigned worker);

  std::vector<std::thread> workers_;
  // Written before the loop's shares are published and not again until every item has finished, so a thread
  // that has claimed an item reads the body of that item's loop.
  const std::function<void(std::size_t, unsigned)>* body_ = nullptr;
  std::vector<Share> shares_;  // one per thread, the caller's first
  std::atomic<std::size_t> loop_count_{0};
  alignas(64) std::atomic<std::size_t> finished_{0};
  std::atomic<unsigned> sleepers_{0};  // workers asleep or about to be, on wake_
  std::atomic<bool> caller_asleep_{false};
  std::atomic<bool> stopping_{false};
  std::atomic<bool> running_{false};  // a loop is in progress (checked in debug builds: not reentrant)
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
};

}  // namespace urushi
