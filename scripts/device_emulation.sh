#!/usr/bin/env bash
# The device tests without a GPU: builds Mote with the device API emulated on the host
# (MOTE_DEVICE_EMULATION: device arrays in host memory, device loops serial, the patterns, list and
# reordering the host's) in build-emu/, and runs the device test programs there (label "device":
# tests/test_device.cpp and tests/test_device_step.cpp, the whole step with backend cuda against
# the CPU). It checks the device step's logic, not CUDA: bench/gpu_check.sh does that on a GPU.
#
#   bash scripts/device_emulation.sh        env: MOTE_EMU_BUILD_DIR (build-emu), MOTE_JOBS
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MOTE_EMU_BUILD_DIR:-$ROOT/build-emu}"
JOBS="${MOTE_JOBS:-$(nproc 2>/dev/null || echo 2)}"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DMOTE_ENABLE_CUDA=OFF -DMOTE_ENABLE_CUDA_CHECK=OFF \
      -DMOTE_DEVICE_EMULATION=ON > /dev/null
cmake --build "$BUILD" -j"$JOBS" --target test_device test_device_step
ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" -L device
