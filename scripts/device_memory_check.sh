#!/usr/bin/env bash
# Out-of-bounds and freed memory in the device loops, without a GPU. On a GPU a loop that reads
# one element past a device array's end, or an array already released, usually reads whatever lies
# there and goes on: a wrong answer, not a crash (compute-sanitizer's memcheck, bench/gpu_check.sh,
# sees it where a GPU is). This builds the emulation (MOTE_DEVICE_EMULATION) with AddressSanitizer
# in build-asan/ (test_device and test_device_step only) and runs the device tests (label
# "device"). The emulated allocator gives each device array exactly the bytes it asked for
# (backends/src/device_host.cpp), so the sanitizer reports any access outside an array, by a
# device loop, an emulated pattern or the host code around them, and the test that made it fails.
# Heap and global objects are checked; the stack is not (asan-stack=0 and no use-after-scope:
# with them GCC 12 took 10 min 46 s on physics/src/host_solver_1d.cpp at -O0, without them 79 s
# at -O1; device arrays are heap memory either way). Leaks are reported too, at each test
# program's exit. About 10 minutes to build and 20 s to run on 2 cores; CI runs it (.ci/run).
#
#   bash scripts/device_memory_check.sh      env: MOTE_MEMORY_BUILD_DIR (build-asan), MOTE_JOBS
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MOTE_MEMORY_BUILD_DIR:-$ROOT/build-asan}"
JOBS="${MOTE_JOBS:-$(nproc 2>/dev/null || echo 2)}"
ASAN=(-fsanitize=address -fno-sanitize-address-use-after-scope --param=asan-stack=0 -fno-omit-frame-pointer)
source "$ROOT/scripts/sanitized_emulation.sh"
sanitized_emulation_build "$BUILD" "${ASAN[@]}"
# halt_on_error: the first report fails the test that showed it, with its stack and the array's
# allocation; allocator_may_return_null: the test of a 4 PiB request sees the refusal a GPU gives,
# not the sanitizer's abort
export ASAN_OPTIONS="halt_on_error=1 exitcode=66 detect_leaks=1 allocator_may_return_null=1 ${ASAN_OPTIONS:-}"
# First the check of the check: the sanitizer must run here, stay silent on a loop that keeps to
# its arrays, and report one that reads one element past an array's end, and one over a released
# array (tests/memory/probe.cpp).
sanitized_probe "$BUILD" "$ROOT/tests/memory/probe.cpp" "$BUILD/memory_probe" "${ASAN[@]}"
probe_must_pass device_memory_check "$BUILD/memory_probe"
probe_must_report device_memory_check "AddressSanitizer: heap-buffer-overflow" "$BUILD/memory_probe" overrun
probe_must_report device_memory_check "AddressSanitizer: heap-use-after-free" "$BUILD/memory_probe" freed
echo "memory probe: AddressSanitizer reports a read one element past a device array and one of a released array, and nothing without them"
echo "== device tests under AddressSanitizer"
ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" -L device
