#!/usr/bin/env bash
# The build without a device backend, as on a machine without the CUDA toolkit (MOTE_ENABLE_CUDA
# and MOTE_ENABLE_CUDA_CHECK then default to OFF): the parts whose code depends on it are built,
# the device API's stub (backends/src/device_stub.cpp, which must follow every change to the
# device headers), the execution spaces (core/src/execution_space.cpp) and the device solver
# (physics/src/device_solver.cpp, with the host's loops behind device_for.hpp), and the device
# tests run: each must skip, saying the build has no device backend. Everything else compiles the
# same as in the main build.
#
#   bash scripts/no_device_check.sh      env: MOTE_NODEV_BUILD_DIR (build-nodev), MOTE_JOBS
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MOTE_NODEV_BUILD_DIR:-$ROOT/build-nodev}"
JOBS="${MOTE_JOBS:-$(nproc 2>/dev/null || echo 2)}"
cmake -S "$ROOT" -B "$BUILD" -G "Unix Makefiles" -DCMAKE_BUILD_TYPE=Release -DMOTE_ENABLE_CUDA=OFF \
      -DMOTE_ENABLE_CUDA_CHECK=OFF -DMOTE_ENABLE_HIP=OFF > /dev/null
cmake --build "$BUILD" -j"$JOBS" --target mote_device test_device
make -C "$BUILD/physics" src/device_solver.o > /dev/null
out=$(ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" -L device -V 2>&1) || { echo "$out"; exit 1; }
echo "$out" | tail -n 3
if ! grep -q "built without the device backend" <<< "$out"; then
  echo "no_device_check: the device tests did not skip for want of a device backend" >&2
  exit 1
fi
echo "no_device_check: the build without a device backend compiles, and its device tests skip"
