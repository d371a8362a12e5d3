#!/usr/bin/env bash
# The device check, for a machine with a GPU (an H100: sm_90), in a few minutes from a fresh
# checkout whose dependencies scripts/setup.sh has installed:
#   1. configures a Release build with the CUDA backend for CMAKE_CUDA_ARCHITECTURES (default 90)
#      and builds only what the check needs (test_device, mote-gpu-bench);
#   2. runs the device tests (ctest label "device": patterns, and the density, hydro force and
#      MHD loops on the device against the CPU to 1e-12);
#   3. runs mote-gpu-bench at 1e6 and 1.6e7 particles (density + hydro force on the device);
# and writes the results under OUT (default: gpu_check/): ctest.log, gpu_bench.json, nvidia-smi.txt.
#
#   bash bench/gpu_check.sh [OUT]      env: MOTE_CUDA_ARCH (90), MOTE_GPU_SIZES (1000000,16000000)
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="${1:-${OUT:-$ROOT/gpu_check}}"
BUILD="${MOTE_GPU_BUILD_DIR:-$ROOT/build-gpu}"
ARCH="${MOTE_CUDA_ARCH:-90}"
SIZES="${MOTE_GPU_SIZES:-1000000,16000000}"
mkdir -p "$OUT"
JOBS="$(nproc 2>/dev/null || echo 4)"
(nvidia-smi || true) > "$OUT/nvidia-smi.txt" 2>&1

echo "== configure ($BUILD, sm_$ARCH)"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DMOTE_ENABLE_CUDA=ON \
      -DCMAKE_CUDA_ARCHITECTURES="$ARCH" -DMOTE_BUILD_APPS=OFF > "$OUT/configure.log" 2>&1 \
  || { tail -30 "$OUT/configure.log"; exit 1; }
echo "== build"
cmake --build "$BUILD" -j"$JOBS" --target test_device mote-gpu-bench > "$OUT/build.log" 2>&1 \
  || { tail -30 "$OUT/build.log"; exit 1; }
echo "== device tests"
rc=0
"$BUILD/tests/test_device" 2>&1 | tee "$OUT/ctest.log" || rc=$?
echo "== mote-gpu-bench --n $SIZES"
"$BUILD/bench/mote-gpu-bench" --n "$SIZES" --json "$OUT/gpu_bench.json" 2>&1 | tee "$OUT/gpu_bench.txt" || rc=$?
echo "== results in $OUT (status $rc)"
exit "$rc"
