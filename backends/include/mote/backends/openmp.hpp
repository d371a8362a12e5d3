// OpenMP backend: the chunks of a launch are shared with a dynamic schedule over num_threads.
#pragma once
#include <cstddef>

namespace mote::backends {

struct OpenMPRunner {
  template <class Body>
  static void run(std::size_t nchunks, int nthreads, const Body& body) {
    const long long nc = static_cast<long long>(nchunks);
#pragma omp parallel for schedule(dynamic, 1) num_threads(nthreads)
    for (long long c = 0; c < nc; ++c) body(static_cast<std::size_t>(c));
  }
};

}  // namespace mote::backends
