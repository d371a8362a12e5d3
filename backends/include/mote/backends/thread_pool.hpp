// The std::thread backend: a persistent pool whose workers and the calling thread share the
// chunks of one launch through an atomic counter. Loop bodies must not throw.
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <thread>
#include <vector>

namespace mote {

class ThreadPool {
 public:
  explicit ThreadPool(int nthreads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return nthreads_; }

  // Calls body(chunk) for every chunk in [0, nchunks), spread over the pool; the caller works too.
  template <class Body>
  void run(std::size_t nchunks, const Body& body) {
    if (nchunks == 0) return;
    if (nthreads_ == 1 || nchunks == 1) {
      for (std::size_t c = 0; c < nchunks; ++c) body(c);
      return;
    }
    run_erased(nchunks, &invoke<Body>, &body);
  }

 private:
  using Thunk = void (*)(const void*, std::size_t);
  template <class Body>
  static void invoke(const void* b, std::size_t c) {
    (*static_cast<const Body*>(b))(c);
  }
  void run_erased(std::size_t nchunks, Thunk thunk, const void* body);
  void worker_loop();
  void drain();

  int nthreads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::size_t generation_ = 0;
  bool stop_ = false;
  // current job
  Thunk thunk_ = nullptr;
  const void* body_ = nullptr;
  std::size_t nchunks_ = 0;
  std::atomic<std::size_t> next_{0};
  int busy_ = 0;
};

}  // namespace mote
