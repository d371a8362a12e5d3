// The device memory space: allocation, transfers and the device count, with every runtime status
// checked (device.hpp).
#include <stdexcept>
#include <string>

#include "mote/backends/device.hpp"
#include "mote/backends/gpu_runtime.hpp"

namespace mote::device {

namespace {
void check(gpuError_t e, const char* what) {
  if (e != gpuSuccess) throw std::runtime_error(std::string("device: ") + what + ": " + gpuGetErrorString(e));
}
}  // namespace

bool built() { return true; }

int count() {
  int n = 0;
  if (gpuGetDeviceCount(&n) != gpuSuccess) {
    (void)gpuGetLastError();  // clear the sticky status: no driver or no device is not an error here
    return 0;
  }
  return n;
}

std::string why() {
  int n = 0;
  const gpuError_t e = gpuGetDeviceCount(&n);
  if (e != gpuSuccess) {
    (void)gpuGetLastError();
    return gpuGetErrorString(e);
  }
  if (n == 0) return "no device";
  gpuDeviceProp p;
  check(gpuGetDeviceProperties(&p, 0), "device properties");
  return std::string(p.name) + ", " + std::to_string(p.totalGlobalMem >> 20) + " MiB";
}

void* allocate(std::size_t bytes) {
  void* p = nullptr;
  check(gpuMalloc(&p, bytes), ("allocate " + std::to_string(bytes) + " bytes").c_str());
  return p;
}
void release(void* p) noexcept {
  if (p) (void)gpuFree(p);
}
void to_device(void* dst, const void* src, std::size_t bytes) {
  if (bytes) check(gpuMemcpy(dst, src, bytes, gpuMemcpyHostToDevice), "copy to device");
}
void to_host(void* dst, const void* src, std::size_t bytes) {
  if (bytes) check(gpuMemcpy(dst, src, bytes, gpuMemcpyDeviceToHost), "copy to host");
}
void synchronize() { check(gpuDeviceSynchronize(), "synchronize"); }

}  // namespace mote::device
