// The memory check's own check (scripts/memory_ub_check.sh): that AddressSanitizer runs on this
// machine and sees an emulated device loop step outside its memory. The array holds 1001 doubles,
// 8008 bytes, which a block rounded up to 64 bytes would pad to 8064 and so hide an overrun of one
// element. With no argument, loops that keep to their memory (no report, exit 0); with "overrun",
// one whose last iteration reads one element past the array's end, as a stencil's i + 1 would (the
// script expects a heap-buffer-overflow report and exit code 66); with "freed", a loop over an
// array already released (heap-use-after-free, 66); with "stack", one whose last iteration reads
// one past a local array of the loop body through a pointer, which no bounds check of an array
// type sees (stack-buffer-overflow, 66).
#include <cstdio>
#include <cstring>

#include "mote/backends/device.hpp"
#include "mote/backends/device_for.hpp"

int main(int argc, char** argv) {
  const std::size_t n = 1001;
  const char* mode = argc > 1 ? argv[1] : "";
  mote::device::Array<double> a(n), b(n);
  double* pa = a.data();
  double* pb = b.data();
  mote::device::parallel_for(n, [=](std::size_t i) { pa[i] = double(i); });
  if (!std::strcmp(mode, "overrun")) {
    mote::device::parallel_for(n, [=](std::size_t i) { pb[i] = pa[i] + pa[i + 1]; });
  } else if (!std::strcmp(mode, "freed")) {
    a = mote::device::Array<double>();
    mote::device::parallel_for(n, [=](std::size_t i) { pb[i] = pa[i]; });
  } else if (!std::strcmp(mode, "stack")) {
    // 3 on the last iteration; made from argc so that the compiler cannot fold it
    const std::size_t past = std::size_t(argc - 2) + 3;
    mote::device::parallel_for(n, [=](std::size_t i) {
      double local[3] = {pa[i], 2 * pa[i], 3 * pa[i]};
      const double* p = local;
      pb[i] = p[i + 1 == n ? past : i % 3];
    });
  } else {
    mote::device::parallel_for(n, [=](std::size_t i) { pb[i] = pa[i] + (i + 1 < n ? pa[i + 1] : 0.0); });
    mote::device::parallel_for(n, [=](std::size_t i) {
      double local[3] = {pa[i], 2 * pa[i], 3 * pa[i]};
      const double* p = local;
      pb[i] += p[i % 3];
    });
  }
  double h[1];
  b.download(h, 1);
  std::printf("%g\n", h[0]);
  return 0;
}
