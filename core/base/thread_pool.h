// A fixed set of worker threads that run index-parallel loops. Work items are handed out dynamically, so which
// thread runs an item varies from run to run; callers keep results deterministic by making every item write only
// its own outputs (a tile, a range of vertices) and never depend on the order in which items finish.
#pragma once

#include <condition_variable>
#include <cstddef>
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
  // [0, size()) and identifies the thread, for per-thread scratch memory. Not reentrant.
  void parallel_for(std::size_t count, const std::function<void(std::size_t item, unsigned worker)>& body);

 private:
  void work(unsigned worker);
  void drain(unsigned worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(std::size_t, unsigned)>* body_ = nullptr;
  std::size_t count_ = 0;
  std::size_t next_ = 0;
  std::size_t finished_ = 0;
  unsigned generation_ = 0;
  unsigned busy_ = 0;
  bool stopping_ = false;
};

}  // namespace urushi
