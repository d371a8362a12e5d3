#!/usr/bin/env bash
# The HIP build of the device backend: the same device sources as CUDA (backends/cuda/*.cu,
# physics/cuda/*.cu) compiled by Debian's hipcc for an AMD GPU architecture (MOTE_ENABLE_HIP,
# rocPRIM for the sort and scan), linked against the HIP runtime, and the device tests run: with
# no AMD GPU they skip with the runtime's reason (hipErrorNoDevice), which checks that the build
# links and the runtime loads. Installs hipcc, libamdhip64-dev and librocprim-dev when missing.
#
#   bash scripts/hip_check.sh      env: MOTE_HIP_BUILD_DIR (build-hip), MOTE_HIP_ARCH (gfx90a),
#                                  MOTE_HIP_FULL=1 (also the whole-step test and the benches), MOTE_JOBS
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MOTE_HIP_BUILD_DIR:-$ROOT/build-hip}"
JOBS="${MOTE_JOBS:-$(nproc 2>/dev/null || echo 2)}"
PACKAGES=(hipcc libamdhip64-dev librocprim-dev)
missing=()
for p in "${PACKAGES[@]}"; do
  [[ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)" == "install ok installed" ]] || missing+=("$p")
done
if ((${#missing[@]})); then
  if [[ "$(id -u)" != 0 ]]; then
    echo "hip_check: missing ${missing[*]}; install as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
  DEBIAN_FRONTEND=noninteractive apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
fi
targets=(mote_device test_device)
apps=OFF
if [[ "${MOTE_HIP_FULL:-0}" == 1 ]]; then
  targets+=(test_device_step mote-bench mote-gpu-bench)
  apps=ON
fi
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DMOTE_ENABLE_CUDA=OFF -DMOTE_ENABLE_CUDA_CHECK=OFF \
      -DMOTE_ENABLE_HIP=ON -DMOTE_HIP_ARCH="${MOTE_HIP_ARCH:-gfx90a}" -DMOTE_BUILD_APPS="$apps" > /dev/null
cmake --build "$BUILD" -j"$JOBS" --target "${targets[@]}"
ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" -L device
