// The host side of the device runtime shared by the GPU builds and the emulation: the count of
// device memory that Mote's arrays hold (device.hpp, memory_use), kept by the backends' allocate
// and release, the bytes copied each way, the loops and reductions launched, and the runtime's
// switches from the environment. The counts are one process's work on its device, as the device's
// memory is; a domain decomposition over MPI gives each rank its own process and so its own count.
#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "mote/backends/device.hpp"

namespace mote::device {

namespace {
std::atomic<std::size_t> held{0}, most{0}, made{0}, up{0}, down{0}, loops{0}, reductions{0};
}  // namespace

namespace detail {
void note_allocated(std::size_t bytes) {
  made.fetch_add(1);
  const std::size_t now = held.fetch_add(bytes) + bytes;
  std::size_t peak = most.load();
  while (now > peak && !most.compare_exchange_weak(peak, now)) {
  }
}
void note_released(std::size_t bytes) { held.fetch_sub(bytes); }
void note_copied(std::size_t bytes, bool to_host) { (to_host ? down : up).fetch_add(bytes); }
void note_loop() { loops.fetch_add(1, std::memory_order_relaxed); }
void note_reduction() { reductions.fetch_add(1, std::memory_order_relaxed); }

bool env_switch(const char* key, bool unset) {
  const char* v = std::getenv(key);
  if (!v || !*v) return unset;
  const std::string s(v);
  if (s == "0" || s == "1") return s == "1";
  throw std::invalid_argument(std::string("environment variable ") + key + ": expected 0 or 1, got '" + s + "'");
}
}  // namespace detail

MemoryUse memory_use() { return {held.load(), most.load(), made.load()}; }
void reset_memory_peak() { most.store(held.load()); }
Transfers transfers() { return {up.load(), down.load()}; }
Launches launches() { return {loops.load(), reductions.load()}; }

}  // namespace mote::device
