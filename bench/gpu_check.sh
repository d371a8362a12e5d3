#!/usr/bin/env bash
# The device check, for a machine with a GPU (an H100: sm_90), in a few minutes from a fresh
# checkout whose dependencies scripts/setup.sh has installed:
#   1. configures a Release build with the CUDA backend for CMAKE_CUDA_ARCHITECTURES (default 90)
#      and builds only what the check needs (test_device, test_device_step, mote-bench,
#      mote-gpu-bench);
#   2. runs the device tests (label "device": patterns, list, reordering, the density, hydro force
#      and MHD loops against the CPU to 1e-12; a few steps of each covered form on the device
#      against the CPU: Sod with every kernel, the dusty wave (one fluid, terminal velocity,
#      two-fluid), the dust diffusion blob, Orszag-Tang, the non-ideal Alfven wave, the dusty disc
#      with accretion);
#   3. runs mote-bench --backend cuda (the whole step on the device, 3D hydro box, M4, double) at
#      1e6 and 1.6e7 particles, and the dusty box at 1e6 with the full one fluid, with
#      terminal-velocity dust and with two-fluid dust; then mote-gpu-bench (the list,
#      density and force loops alone, and the device list checked against the host's);
# and writes the results under OUT (default: gpu_check/): device_tests.log, bench.json,
# bench_dust.json, bench_tva.json, bench_two_fluid.json, gpu_bench.json, nvidia-smi.txt.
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
      -DCMAKE_CUDA_ARCHITECTURES="$ARCH" > "$OUT/configure.log" 2>&1 \
  || { tail -30 "$OUT/configure.log"; exit 1; }
echo "== build"
cmake --build "$BUILD" -j"$JOBS" --target test_device test_device_step mote-bench mote-gpu-bench > "$OUT/build.log" 2>&1 \
  || { tail -30 "$OUT/build.log"; exit 1; }
echo "== device tests"
rc=0
"$BUILD/tests/test_device" 2>&1 | tee "$OUT/device_tests.log" || rc=$?
"$BUILD/tests/test_device_step" 2>&1 | tee -a "$OUT/device_tests.log" || rc=$?
echo "== mote-bench --backend cuda --n $SIZES (whole step)"
"$BUILD/bench/mote-bench" --backend cuda --n "$SIZES" --steps 5 --repeats 3 --no-stream \
  --json "$OUT/bench.json" 2>&1 | tee "$OUT/bench.txt" || rc=$?
# the dusty box at 1e6 gas particles, dust-to-gas 0.01, with one dust method: dust_bench NAME WHAT ARGS
dust_bench() {
  local name="$1" what="$2"
  shift 2
  echo "== mote-bench --backend cuda, $what (whole step)"
  MOTE_PROFILE=1 "$BUILD/bench/mote-bench" --backend cuda --n 1000000 --steps 5 --repeats 3 --no-stream \
    --set setup.dust_to_gas=0.01 "$@" --json "$OUT/bench_$name.json" 2>&1 | tee "$OUT/bench_$name.txt" || rc=$?
}
dust_bench dust "one-fluid dust" --set dust.method=one_fluid
dust_bench tva "terminal-velocity dust" --set dust.method=tva --set dust.ts=1e-4
dust_bench two_fluid "two-fluid dust, a dust lattice beside the gas" --set dust.method=two_fluid
echo "== mote-gpu-bench --n $SIZES (loops alone)"
"$BUILD/bench/mote-gpu-bench" --n "$SIZES" --json "$OUT/gpu_bench.json" 2>&1 | tee "$OUT/gpu_bench.txt" || rc=$?
echo "== results in $OUT (status $rc)"
exit "$rc"
