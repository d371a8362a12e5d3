// Thread pool of the Threads backend (see thread_pool.hpp).
#include "mote/backends/thread_pool.hpp"

namespace mote {

ThreadPool::ThreadPool(int nthreads) : nthreads_(nthreads < 1 ? 1 : nthreads) {
  for (int t = 1; t < nthreads_; ++t) workers_.emplace_back([this] { worker_loop(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::drain() {
  for (;;) {
    std::size_t c = next_.fetch_add(1, std::memory_order_relaxed);
    if (c >= nchunks_) break;
    thunk_(body_, c);
  }
}

void ThreadPool::run_erased(std::size_t nchunks, Thunk thunk, const void* body) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    thunk_ = thunk;
    body_ = body;
    nchunks_ = nchunks;
    next_.store(0, std::memory_order_relaxed);
    busy_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  wake_.notify_all();
  drain();
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return busy_ == 0; });
}

void ThreadPool::worker_loop() {
  std::size_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    drain();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--busy_ == 0) done_.notify_one();
    }
  }
}

}  // namespace mote
