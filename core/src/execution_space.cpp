// Execution space construction and backend names (see execution_space.hpp).
#include "mote/core/execution_space.hpp"

#include <algorithm>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "mote/backends/build_config.hpp"
#if MOTE_HAVE_THREADS
#include "mote/backends/thread_pool.hpp"
#endif

namespace mote {

const char* backend_name(Backend b) {
  switch (b) {
    case Backend::Serial: return "serial";
    case Backend::Threads: return "threads";
    case Backend::OpenMP: return "openmp";
    case Backend::Cuda: return "cuda";
  }
  return "?";
}

Backend parse_backend(const std::string& name) {
  for (Backend b : {Backend::Serial, Backend::Threads, Backend::OpenMP, Backend::Cuda})
    if (name == backend_name(b)) return b;
  throw std::invalid_argument("unknown backend '" + name + "' (choose serial, threads, openmp or cuda)");
}

bool backend_enabled(Backend b) {
  switch (b) {
    case Backend::Serial: return true;
    case Backend::Threads: return MOTE_HAVE_THREADS;
    case Backend::OpenMP: return MOTE_HAVE_OPENMP;
    case Backend::Cuda: return MOTE_HAVE_DEVICE;  // the step on the device (physics/src/device_solver.cpp)
  }
  return false;
}

std::vector<Backend> enabled_backends() {
  std::vector<Backend> out;
  for (Backend b : {Backend::Serial, Backend::Threads, Backend::OpenMP, Backend::Cuda})
    if (backend_enabled(b)) out.push_back(b);
  return out;
}

int hardware_threads() { return std::max(1u, std::thread::hardware_concurrency()); }

ExecutionSpace ExecutionSpace::create(Backend backend, int threads) {
  if (!backend_enabled(backend))
    throw std::invalid_argument(std::string("backend '") + backend_name(backend) +
                                "' is not compiled into this build of Mote");
  ExecutionSpace ex;
  ex.backend_ = backend;
  ex.threads_ = backend == Backend::Serial ? 1 : (threads > 0 ? threads : hardware_threads());
#if MOTE_HAVE_THREADS
  if (backend == Backend::Threads) ex.pool_ = std::make_shared<ThreadPool>(ex.threads_);
#endif
  return ex;
}

std::string ExecutionSpace::describe() const {
  std::ostringstream os;
  os << backend_name(backend_) << " x" << threads_;
  return os.str();
}

void Profiler::print(std::ostream& os) const {
  std::vector<std::pair<std::string, Entry>> rows(entries_.begin(), entries_.end());
  std::sort(rows.begin(), rows.end(),
            [](const auto& a, const auto& b) { return a.second.seconds > b.second.seconds; });
  double total = 0.0;
  for (const auto& r : rows) total += r.second.seconds;
  const std::ios::fmtflags flags = os.flags();
  const std::streamsize prec = os.precision();
  os << "# timers (label, calls, seconds, share)\n";
  for (const auto& r : rows) {
    os << "#   " << std::left << std::setw(28) << r.first << std::right << std::setw(9) << r.second.calls
       << std::setw(12) << std::fixed << std::setprecision(4) << r.second.seconds << std::setw(8)
       << std::setprecision(1) << (total > 0 ? 100.0 * r.second.seconds / total : 0.0) << " %\n";
  }
  os.flags(flags);
  os.precision(prec);
}

}  // namespace mote
