// The device (GPU) memory space and patterns of the kernel layer, as seen from host code: plain
// C++, no CUDA header, so every translation unit can hold device arrays and call the patterns.
// The patterns are defined in backends/cuda/ (nvcc, or hipcc from the same source through
// gpu_runtime.hpp) and, for loop bodies, instantiated there per functor type (device_for.hpp).
// Every call checks the runtime's status and throws std::runtime_error naming the call and the
// reason; count() is 0, never an error, where no device or driver is present.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mote::device {

// Usable devices (0 without a GPU, a driver, or a device build); why() says which.
int count();
std::string why();
bool built();  // this build has the device backend (MOTE_ENABLE_CUDA)

// Device memory. On a GPU that supports it, allocate and release go through the device's
// stream-ordered pool, which keeps what is released for the next request instead of handing it back
// to the driver (no driver allocation and no device-wide synchronisation per temporary array;
// the pool's memory goes back to the driver where a request would otherwise fail). MOTE_DEVICE_POOL=0
// in the environment turns the pool off (plain allocation, for comparison). release takes the
// size that allocate was given.
void* allocate(std::size_t bytes);
void release(void* p, std::size_t bytes) noexcept;
bool pooled();  // allocations come from the stream-ordered pool

// Every launch, copy and library call goes to the default stream, so the device runs them in
// order. By default each launch also waits for its kernel (MOTE_DEVICE_SYNC=1): a fault is then
// reported by the call that made it, and the host's clock times each part of the step. With
// MOTE_DEVICE_SYNC=0 the host runs ahead to the next copy to the host or reduction, which is where
// a fault then surfaces, and the profiler's parts are no longer the device's times (the step's
// is: a step ends in a reduction). sync_each_launch() says which (the emulation's loops always do).
bool sync_each_launch();

// The bytes of device memory that Mote's arrays hold now, and the most they have held since the
// start or the last reset_memory_peak(), in this process (library scratch included; the pool's
// cached, unused memory and the driver's own not). The same count in the emulation, whose
// allocations have the device's sizes, except the GPU libraries' scratch (the host's patterns need
// none).
struct MemoryUse {
  std::size_t bytes = 0, peak_bytes = 0;
  std::size_t allocations = 0;  // arrays allocated since the start (each one a driver call without the pool)
};
MemoryUse memory_use();
void reset_memory_peak();
// The bytes copied to and from the device since the start (to_device and to_host), in this process.
struct Transfers {
  std::size_t to_device_bytes = 0, to_host_bytes = 0;
};
Transfers transfers();
// The device work the host has asked for since the start, in this process: loops (parallel_for,
// one kernel each) and reductions (reduce_sum, reduce_max, reduce_min: two kernels each, and a
// wait for their result). A rebuild's library calls (sort, scan, gather) are not in the count.
// The emulation counts the same calls, so its figures are the device's.
struct Launches {
  std::size_t loops = 0, reductions = 0;
};
Launches launches();
namespace detail {
// the count behind memory_use, kept by each backend's allocate and release
void note_allocated(std::size_t bytes);
void note_released(std::size_t bytes);
void note_copied(std::size_t bytes, bool to_host);  // kept by each backend's to_device and to_host
void note_loop();                                    // kept by parallel_for
void note_reduction();                               // kept by the reductions
// A runtime switch from the environment: unset (or empty) gives the default, "0" and "1" off and
// on; anything else throws std::invalid_argument naming the variable and what it expects.
bool env_switch(const char* key, bool unset);
}  // namespace detail
void to_device(void* dst, const void* src, std::size_t bytes);
void to_host(void* dst, const void* src, std::size_t bytes);
void synchronize();

// A typed array in device memory: owns its allocation (moves, never copies).
template <class T>
class Array {
 public:
  Array() = default;
  explicit Array(std::size_t n) : n_(n), p_(n ? static_cast<T*>(allocate(n * sizeof(T))) : nullptr) {}
  explicit Array(const std::vector<T>& host) : Array(host.size()) { upload(host.data(), host.size()); }
  Array(const T* host, std::size_t n) : Array(n) { upload(host, n); }
  ~Array() { release(p_, n_ * sizeof(T)); }
  Array(Array&& o) noexcept : n_(o.n_), p_(o.p_) { o.n_ = 0, o.p_ = nullptr; }
  Array& operator=(Array&& o) noexcept {
    if (this != &o) {
      release(p_, n_ * sizeof(T));
      n_ = o.n_, p_ = o.p_;
      o.n_ = 0, o.p_ = nullptr;
    }
    return *this;
  }
  Array(const Array&) = delete;
  Array& operator=(const Array&) = delete;

  void upload(const T* host, std::size_t n) { to_device(p_, host, n * sizeof(T)); }
  void download(T* host, std::size_t n) const { to_host(host, p_, n * sizeof(T)); }
  std::vector<T> host() const {
    std::vector<T> v(n_);
    download(v.data(), n_);
    return v;
  }
  T* data() { return p_; }
  const T* data() const { return p_; }
  std::size_t size() const { return n_; }

 private:
  std::size_t n_ = 0;
  T* p_ = nullptr;
};

// Patterns on device pointers (defined in backends/cuda/patterns.cu):
// keys and values sorted together by key (stable radix sort; the Morton ordering of a rebuild)
void sort_pairs(std::uint64_t* keys, std::uint32_t* values, std::size_t n);
// out[i] = sum_{k<i} in[k], out[n] = the total (out holds n + 1)
void exclusive_scan(const std::uint32_t* in, std::uint64_t* out, std::size_t n);
// each list of a CSR layout sorted: out[off[s] .. off[s + 1]) holds in's entries of segment s in
// ascending order, for s < nseg (in and out hold off[nseg] values; the neighbour lists' last step)
void sort_segments(const std::uint32_t* in, std::uint32_t* out, std::size_t nseg, const std::uint64_t* off);
// sum, max and min of n values, reduced in a fixed tree (the same bits on every run)
double reduce_sum(const double* v, std::size_t n);
double reduce_max(const double* v, std::size_t n);
double reduce_min(const double* v, std::size_t n);
// the largest of n counts (0 where n is 0)
std::uint32_t reduce_max(const std::uint32_t* v, std::size_t n);

}  // namespace mote::device
