// The race check's own check (scripts/device_race_check.sh): that ThreadSanitizer runs on this
// machine and sees a race between two iterations of an emulated device loop. With no argument, a
// loop whose iterations touch their own element only (no report, exit 0); with "race", one whose
// iteration i also reads element i + 1, which iteration i + 1 writes: the race a GPU would have,
// which the sanitizer must report (the script expects its exit code, 66).
#include <cstdio>
#include <cstring>
#include <vector>

#include "mote/backends/device_for.hpp"

int main(int argc, char** argv) {
  std::vector<double> a(1000, 1.0);
  double* p = a.data();
  const std::size_t n = a.size();
  if (argc > 1 && !std::strcmp(argv[1], "race"))
    mote::device::parallel_for(n, [=](std::size_t i) { p[i] = 0.5 * (p[i] + p[(i + 1) % n]); });
  else
    mote::device::parallel_for(n, [=](std::size_t i) { p[i] = 0.5 * p[i] + double(i); });
  std::printf("%g\n", a[7]);
  return 0;
}
