// The memory check's own check (scripts/device_memory_check.sh): that AddressSanitizer runs on
// this machine and sees an emulated device loop step outside a device array. The array holds 1001
// doubles, 8008 bytes, which a block rounded up to 64 bytes would pad to 8064 and so hide an
// overrun of one element. With no argument, a loop that keeps to the array (no report, exit 0);
// with "overrun", one whose last iteration reads one element past the end, as a stencil's i + 1
// would (the script expects a heap-buffer-overflow report and exit code 66); with "freed", a loop
// over an array already released (heap-use-after-free, 66).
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
  } else {
    mote::device::parallel_for(n, [=](std::size_t i) { pb[i] = pa[i] + (i + 1 < n ? pa[i + 1] : 0.0); });
  }
  double h[1];
  b.download(h, 1);
  std::printf("%g\n", h[0]);
  return 0;
}
