// The undefined-behaviour check's own check (scripts/memory_ub_check.sh): that
// UndefinedBehaviorSanitizer runs on this machine and stops an emulated device loop at three kinds
// of undefined behaviour an SPH step can reach from a bad particle. With no argument, loops that
// stay defined (no report, exit 0). With "overflow", a signed integer overflow, as a cell's linear
// index multiplied out in int would give on a large grid. With "cast", a double outside int's
// range converted to int, as a NaN or escaped position turned into a cell coordinate would give.
// With "bounds", an index one past a fixed-size array, as a stencil's offset would give. Each is
// expected to stop the program with "runtime error" and exit code 66.
#include <climits>
#include <cstdio>
#include <cstring>

#include "mote/backends/device.hpp"
#include "mote/backends/device_for.hpp"

int main(int argc, char** argv) {
  const std::size_t n = 1000;
  const char* mode = argc > 1 ? argv[1] : "";
  // 1, made from argc so that the compiler cannot fold the values below
  const int one = argc > 1 ? 1 : argc;
  mote::device::Array<int> cells(n);
  mote::device::Array<double> x(n);
  int* pc = cells.data();
  double* px = x.data();
  const double scale = !std::strcmp(mode, "cast") ? 1e300 : 1.0;
  mote::device::parallel_for(n, [=](std::size_t i) { px[i] = scale * double(i) / double(n); });
  if (!std::strcmp(mode, "overflow")) {
    // the last iterations multiply past INT_MAX
    const int big = INT_MAX / int(n) * 2 * one;
    mote::device::parallel_for(n, [=](std::size_t i) { pc[i] = int(i) * big; });
  } else if (!std::strcmp(mode, "bounds")) {
    mote::device::parallel_for(n, [=](std::size_t i) {
      int stencil[3] = {int(i), int(i) + 1, int(i) + 2};
      const int k = i + 1 == n ? 2 + one : int(i % 3);  // 3 on the last iteration
      pc[i] = stencil[k];
    });
  } else {
    // "cast" and the clean run: x in [0, 1) with scale 1, up to 1e300 with "cast"
    mote::device::parallel_for(n, [=](std::size_t i) { pc[i] = static_cast<int>(px[i] * 64.0); });
  }
  int h[1];
  cells.download(h, 1);
  std::printf("%d\n", h[0]);
  return 0;
}
