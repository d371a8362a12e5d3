// The device tests' guard: skip, with the runtime's reason, where the device backend is not built
// or no device is usable (tests/test_device.cpp, tests/test_device_step.cpp); and the runtime's
// environment switches set for a scope.
#pragma once
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "mote/backends/device.hpp"

#define MOTE_REQUIRE_DEVICE()                                                               \
  do {                                                                                      \
    if (!::mote::device::built()) GTEST_SKIP() << ::mote::device::why();                    \
    if (::mote::device::count() == 0) GTEST_SKIP() << "no usable GPU: " << ::mote::device::why(); \
  } while (0)

namespace mote {

// An environment variable set for a scope, and put back as it was after it.
class ScopedEnv {
 public:
  ScopedEnv(const char* key, const char* value) : key_(key) {
    if (const char* old = std::getenv(key)) old_ = old, had_ = true;
    setenv(key, value, 1);
  }
  ~ScopedEnv() {
    if (had_) setenv(key_, old_.c_str(), 1);
    else unsetenv(key_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* key_;
  std::string old_;
  bool had_ = false;
};

}  // namespace mote
