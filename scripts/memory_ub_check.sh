#!/usr/bin/env bash
# Memory errors and undefined behaviour in the CPU solver and in the device loops, which no other
# check sees. This builds the whole tree, the device emulation included (MOTE_DEVICE_EMULATION),
# with clang's AddressSanitizer and UndefinedBehaviorSanitizer together in build-asan-ubsan/, and
# runs the test suite as the README's test command does (label "long" excluded), the device tests
# (label "device") among them.
#   AddressSanitizer: a read or write outside a heap, stack or global object, or of memory already
#   released, and memory never released (at each test program's exit). On a GPU a loop that reads
#   one element past a device array's end, or an array already released, reads whatever lies
#   there and goes on: a wrong answer, not a crash (compute-sanitizer's memcheck,
#   bench/gpu_check.sh, sees it where a GPU is). The emulated allocator gives each device array
#   exactly the bytes it asked for (backends/src/device_host.cpp), so an access even one element
#   past an array is reported.
#   UndefinedBehaviorSanitizer: a signed integer that overflows, a double outside int's range
#   converted to int (a NaN or escaped position made into a cell coordinate), an index past a
#   fixed-size array, a misaligned or null access, a shift past the width. Optimised code gives
#   such a program any meaning, and a GPU build of the same loops another one.
# Each report stops the test that made it (halt_on_error, -fno-sanitize-recover), with its stack.
# Clang, because it builds this tree in about half GCC's time with a sanitizer
# (physics/src/host_solver_3d.cpp at -O1 with UBSan: 139 s against 269 s, the two compiling side by
# side), and with the stack checked: GCC 12 took 10 min 46 s on host_solver_1d.cpp with its stack
# instrumentation, at -O0. One build for both sanitizers: in a clean-clone run of .ci/run on 2
# cores this script took 25 min 11 s (about 15 to build from clean and the probes, 9 min 36 s of
# tests), where a GCC AddressSanitizer build of the device tests alone and a clang
# UndefinedBehaviorSanitizer build of the whole tree had taken 14 and 19.7 min. CI runs it (.ci/run). Installs clang, its OpenMP runtime and its
# sanitizer runtimes when missing.
#
#   bash scripts/memory_ub_check.sh [extra ctest arguments]
#     env: MOTE_SAN_BUILD_DIR (build-asan-ubsan), MOTE_SAN_CXX (clang++), MOTE_SAN_CC (clang),
#          MOTE_JOBS
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MOTE_SAN_BUILD_DIR:-$ROOT/build-asan-ubsan}"
JOBS="${MOTE_JOBS:-$(nproc 2>/dev/null || echo 2)}"
CXX_SAN="${MOTE_SAN_CXX:-clang++}"
CC_SAN="${MOTE_SAN_CC:-clang}"
source "$ROOT/scripts/sanitized_emulation.sh"
[[ -n "${MOTE_SAN_CXX:-}" ]] || need_clang memory_ub_check
SAN=(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
# -O1 -gline-tables-only: the build about as fast as it can be with the sanitizers (full -g took
# 12 % longer on host_solver_3d.cpp), with file and line in every report's stack, and asserts on
# (no NDEBUG)
CC="$CC_SAN" CXX="$CXX_SAN" cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" -DMOTE_ENABLE_CUDA=OFF \
  -DMOTE_ENABLE_CUDA_CHECK=OFF -DMOTE_DEVICE_EMULATION=ON "-DCMAKE_CXX_FLAGS=${SAN[*]}" \
  "-DCMAKE_EXE_LINKER_FLAGS=${SAN[*]}" "-DCMAKE_SHARED_LINKER_FLAGS=${SAN[*]}" > /dev/null
cmake --build "$BUILD" -j"$JOBS"
# allocator_may_return_null: the test of a 4 PiB request sees the refusal a GPU gives, not the
# sanitizer's abort
export ASAN_OPTIONS="halt_on_error=1 exitcode=66 detect_leaks=1 allocator_may_return_null=1 ${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1 halt_on_error=1 exitcode=66 ${UBSAN_OPTIONS:-}"
# First the check of the check: the sanitizers must run here, stay silent on device loops that keep
# to their memory and are defined, and stop one at each of three kinds of memory error
# (tests/memory/probe.cpp) and three kinds of undefined behaviour (tests/ub/probe.cpp). This build
# has the OpenMP backend, so the probes link its runtime.
sanitized_probe "$BUILD" "$ROOT/tests/memory/probe.cpp" "$BUILD/memory_probe" "${SAN[@]}" -fopenmp
probe_must_pass memory_ub_check "$BUILD/memory_probe"
probe_must_report memory_ub_check "AddressSanitizer: heap-buffer-overflow" "$BUILD/memory_probe" overrun
probe_must_report memory_ub_check "AddressSanitizer: heap-use-after-free" "$BUILD/memory_probe" freed
probe_must_report memory_ub_check "AddressSanitizer: stack-buffer-overflow" "$BUILD/memory_probe" stack
echo "memory probe: AddressSanitizer reports a read one element past a device array, one of a released array and one past a loop body's local array, and nothing without them"
sanitized_probe "$BUILD" "$ROOT/tests/ub/probe.cpp" "$BUILD/ub_probe" "${SAN[@]}" -fopenmp
probe_must_pass memory_ub_check "$BUILD/ub_probe"
probe_must_report memory_ub_check "runtime error: signed integer overflow" "$BUILD/ub_probe" overflow
probe_must_report memory_ub_check "is outside the range of representable values" "$BUILD/ub_probe" cast
probe_must_report memory_ub_check "runtime error: index 3 out of bounds" "$BUILD/ub_probe" bounds
echo "ub probe: UndefinedBehaviorSanitizer stops a device loop at a signed overflow, a double cast out of int's range and an index past an array, and is silent without them"
echo "== the test suite (label \"long\" excluded) under AddressSanitizer and UndefinedBehaviorSanitizer"
ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" -LE long "$@"
