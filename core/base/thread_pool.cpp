#include "core/base/thread_pool.h"

#include <algorithm>

namespace urushi {

ThreadPool::ThreadPool(unsigned threads) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  for (unsigned i = 1; i < threads; ++i) workers_.emplace_back([this, i] { work(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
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
  {
    std::lock_guard lock(mutex_);
    body_ = &body;
    count_ = count;
    next_ = 0;
    finished_ = 0;
    ++generation_;
  }
  wake_.notify_all();
  drain(0);
  std::unique_lock lock(mutex_);
  done_.wait(lock, [this] { return finished_ == count_ && busy_ == 0; });
  body_ = nullptr;
}

void ThreadPool::drain(unsigned worker) {
  std::unique_lock lock(mutex_);
  ++busy_;
  while (next_ < count_) {
    std::size_t item = next_++;
    const auto* body = body_;
    lock.unlock();
    (*body)(item, worker);
    lock.lock();
    ++finished_;
  }
  --busy_;
  if (finished_ == count_ && busy_ == 0) done_.notify_all();
}

void ThreadPool::work(unsigned worker) {
  unsigned seen = 0;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
    }
    drain(worker);
  }
}

}  // namespace urushi
