// The device tests' guard: skip, with the runtime's reason, where the device backend is not built
// or no device is usable (tests/test_device.cpp, tests/test_device_step.cpp).
#pragma once
#include <gtest/gtest.h>

#include "mote/backends/device.hpp"

#define MOTE_REQUIRE_DEVICE()                                                               \
  do {                                                                                      \
    if (!::mote::device::built()) GTEST_SKIP() << ::mote::device::why();                    \
    if (::mote::device::count() == 0) GTEST_SKIP() << "no usable GPU: " << ::mote::device::why(); \
  } while (0)
