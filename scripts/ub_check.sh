#!/usr/bin/env bash
# Undefined behaviour in the CPU solver and in the device loops, which no other check sees: a
# signed integer that overflows, a double outside int's range converted to int (a NaN or escaped
# position made into a cell coordinate), an index past a fixed-size array, a misaligned or null
# access, a shift past the width. Optimised code gives such a program any meaning, and a GPU build
# of the same loops another one. This builds the whole tree, the device emulation included
# (MOTE_DEVICE_EMULATION), with clang's UndefinedBehaviorSanitizer in build-ubsan/, and runs the
# test suite as the README's test command does (label "long" excluded), the device tests (label
# "device") among them. Each report stops the test that made it (-fno-sanitize-recover), with its
# stack. Clang, because it builds this tree in about half GCC's time with the sanitizer
# (physics/src/host_solver_3d.cpp at -O1: 139 s against 269 s, the two compiling side by side).
# About 13 minutes to build from clean and 7 to run on 2 cores; CI runs it (.ci/run). Installs
# clang, its OpenMP runtime and its sanitizer runtimes when missing.
#
#   bash scripts/ub_check.sh [extra ctest arguments]
#     env: MOTE_UB_BUILD_DIR (build-ubsan), MOTE_UB_CXX (clang++), MOTE_UB_CC (clang), MOTE_JOBS
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MOTE_UB_BUILD_DIR:-$ROOT/build-ubsan}"
JOBS="${MOTE_JOBS:-$(nproc 2>/dev/null || echo 2)}"
CXX_UB="${MOTE_UB_CXX:-clang++}"
CC_UB="${MOTE_UB_CC:-clang}"
PACKAGES=(clang libomp-dev libclang-rt-dev)
missing=()
for p in "${PACKAGES[@]}"; do
  [[ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)" == "install ok installed" ]] || missing+=("$p")
done
if ((${#missing[@]})) && [[ -z "${MOTE_UB_CXX:-}" ]]; then
  if [[ "$(id -u)" != 0 ]]; then
    echo "ub_check: missing ${missing[*]}; install as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
  DEBIAN_FRONTEND=noninteractive apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
fi
UB=(-fsanitize=undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
# -O1 -g: the build about as fast as it can be with the sanitizer, and asserts on (no NDEBUG)
CC="$CC_UB" CXX="$CXX_UB" cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g" -DMOTE_ENABLE_CUDA=OFF -DMOTE_ENABLE_CUDA_CHECK=OFF \
  -DMOTE_DEVICE_EMULATION=ON "-DCMAKE_CXX_FLAGS=${UB[*]}" "-DCMAKE_EXE_LINKER_FLAGS=${UB[*]}" \
  "-DCMAKE_SHARED_LINKER_FLAGS=${UB[*]}" > /dev/null
cmake --build "$BUILD" -j"$JOBS"
export UBSAN_OPTIONS="print_stacktrace=1 halt_on_error=1 exitcode=66 ${UBSAN_OPTIONS:-}"
# First the check of the check: the sanitizer must run here, stay silent on device loops that are
# defined, and stop one at each of three kinds of undefined behaviour (tests/ub/probe.cpp). This
# build has the OpenMP backend, so the probe links its runtime.
source "$ROOT/scripts/sanitized_emulation.sh"
sanitized_probe "$BUILD" "$ROOT/tests/ub/probe.cpp" "$BUILD/ub_probe" "${UB[@]}" -fopenmp
probe_must_pass ub_check "$BUILD/ub_probe"
probe_must_report ub_check "runtime error: signed integer overflow" "$BUILD/ub_probe" overflow
probe_must_report ub_check "is outside the range of representable values" "$BUILD/ub_probe" cast
probe_must_report ub_check "runtime error: index 3 out of bounds" "$BUILD/ub_probe" bounds
echo "ub probe: UndefinedBehaviorSanitizer stops a device loop at a signed overflow, a double cast out of int's range and an index past an array, and is silent without them"
echo "== the test suite (label \"long\" excluded) under UndefinedBehaviorSanitizer"
ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" -LE long "$@"
