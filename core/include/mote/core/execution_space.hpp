// Execution spaces: the run-time choice of backend (Serial, Threads, OpenMP, later CUDA) and
// thread count. An ExecutionSpace is a small value passed to every launch; it owns no global state,
// so several can coexist (one per domain when MPI decomposition arrives).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "mote/core/profiler.hpp"

namespace mote {

enum class Backend { Serial, Threads, OpenMP, Cuda };

const char* backend_name(Backend b);
// Parses "serial", "threads", "openmp", "cuda"; throws std::invalid_argument naming the choices.
Backend parse_backend(const std::string& name);
// Backends compiled into this build, in the order above.
std::vector<Backend> enabled_backends();
bool backend_enabled(Backend b);
// Hardware threads of this machine (at least 1).
int hardware_threads();

class ThreadPool;  // backends/threads

class ExecutionSpace {
 public:
  // threads <= 0 selects every hardware thread (Serial always uses one).
  // Throws std::invalid_argument when the backend is not compiled in.
  static ExecutionSpace create(Backend backend, int threads = 0);
  static ExecutionSpace serial() { return create(Backend::Serial, 1); }

  Backend backend() const { return backend_; }
  int concurrency() const { return threads_; }
  ThreadPool* pool() const { return pool_.get(); }
  Profiler* profiler() const { return profiler_.get(); }
  std::string describe() const;

 private:
  Backend backend_ = Backend::Serial;
  int threads_ = 1;
  std::shared_ptr<ThreadPool> pool_;
  std::shared_ptr<Profiler> profiler_ = std::make_shared<Profiler>();
};

}  // namespace mote
