// Serial backend: runs the chunks of a launch in order on the calling thread.
#pragma once
#include <cstddef>

namespace mote::backends {

struct SerialRunner {
  template <class Body>
  static void run(std::size_t nchunks, const Body& body) {
    for (std::size_t c = 0; c < nchunks; ++c) body(c);
  }
};

}  // namespace mote::backends
