#!/usr/bin/env bash
# The device tests without a GPU: builds Mote with the device API emulated on the host
# (MOTE_DEVICE_EMULATION: device arrays in host memory, device loops serial, the patterns and the
# reordering the host's, the neighbour list the device's own build over them) in build-emu/, and
# runs the device test programs there (label "device": tests/test_device.cpp and
# tests/test_device_step.cpp, the whole step with backend cuda against the CPU), then once more
# with every device loop run from its last index down (MOTE_EMULATION_LOOPS=reverse). It checks
# the device step's logic, not CUDA: bench/gpu_check.sh does that on a GPU.
#
# The CPU pair loops and the list build have AVX-512, AVX2 and plain forms, and the main build
# (-march=native) tests only the one its machine has. So on a machine with AVX-512 this build
# targets x86-64-v3 (AVX2 and FMA, no AVX-512) instead, and runs the unit tests (label "unit":
# lists against brute force, loops against their scalar forms, the record transposes) besides the
# device tests: between them the two builds test both SIMD forms. MOTE_EMU_MARCH overrides the
# choice (e.g. x86-64 for the plain loops; "native" for the main build's).
#
#   bash scripts/device_emulation.sh        env: MOTE_EMU_BUILD_DIR (build-emu), MOTE_JOBS, MOTE_EMU_MARCH
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MOTE_EMU_BUILD_DIR:-$ROOT/build-emu}"
JOBS="${MOTE_JOBS:-$(nproc 2>/dev/null || echo 2)}"
MARCH="${MOTE_EMU_MARCH:-}"
if [ -z "$MARCH" ]; then
  if [ "$(uname -m)" = x86_64 ] && grep -qw avx512f /proc/cpuinfo 2>/dev/null; then MARCH=x86-64-v3; else MARCH=native; fi
fi
ISA=(-DMOTE_NATIVE=ON -DCMAKE_CXX_FLAGS=)
TARGETS=(test_device test_device_step)
LABELS=device
if [ "$MARCH" != native ]; then
  ISA=(-DMOTE_NATIVE=OFF "-DCMAKE_CXX_FLAGS=-march=$MARCH")
  TARGETS+=(mote_unit_tests)
  LABELS="device|unit"
fi
echo "device emulation build: -march=$MARCH, tests labelled $LABELS"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DMOTE_ENABLE_CUDA=OFF -DMOTE_ENABLE_CUDA_CHECK=OFF \
      -DMOTE_DEVICE_EMULATION=ON "${ISA[@]}" > /dev/null
cmake --build "$BUILD" -j"$JOBS" --target "${TARGETS[@]}"
ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" -L "$LABELS"
# Each device loop again from its last index down: a GPU runs a loop's iterations in no order, and a
# body that reads what another iteration of its loop writes computes something else in this order,
# so the comparisons with the CPU fail (the races themselves: scripts/device_race_check.sh).
echo "device tests with every device loop in reverse order (MOTE_EMULATION_LOOPS=reverse)"
MOTE_EMULATION_LOOPS=reverse ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" -L device
