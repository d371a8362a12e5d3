#!/usr/bin/env bash
# Races in the device loops, without a GPU. A GPU runs a loop's iterations at once and in no
# order, so a loop body that reads what another iteration of the same loop writes, or writes what
# another reads or writes (but through atomics), gives wrong answers there that the serial host
# emulation never shows. This builds the emulation (MOTE_DEVICE_EMULATION) with ThreadSanitizer
# in build-tsan/ (test_device and test_device_step only) and runs the device tests (label
# "device") with MOTE_EMULATION_LOOPS=threads: each loop over 4 threads, index i on thread
# i mod 4, so that neighbours in the Morton order fall on different threads. The sanitizer then
# reports any two accesses to one address from two iterations of a loop, one of them a write, that
# no atomic orders, and the test that made them fails. The host's own code (the CPU solver the
# tests compare with, the emulated sort, scan and reductions) runs on one thread. The order
# check without threads (MOTE_EMULATION_LOOPS=reverse) is in scripts/device_emulation.sh.
# Clang, installed when missing with its sanitizer runtimes. About 6 minutes to build and 1.5 to
# run on 2 cores; CI runs it (.ci/run).
#
#   bash scripts/device_race_check.sh        env: MOTE_RACE_BUILD_DIR (build-tsan), MOTE_JOBS
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MOTE_RACE_BUILD_DIR:-$ROOT/build-tsan}"
JOBS="${MOTE_JOBS:-$(nproc 2>/dev/null || echo 2)}"
TSAN=(-fsanitize=thread -fno-omit-frame-pointer)
source "$ROOT/scripts/sanitized_emulation.sh"
# clang: in a clean-clone run of .ci/run on 2 cores this script took 463 s, against 716 s with
# GCC (its tests 77 s against 212 s)
need_clang device_race_check
CC=clang CXX=clang++ sanitized_emulation_build "$BUILD" "${TSAN[@]}"
# halt_on_error: the first report fails the test that showed it, with the two stacks;
# allocator_may_return_null: the test of a 4 PiB request sees the refusal a GPU gives, not the
# sanitizer's abort
export TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1 allocator_may_return_null=1 ${TSAN_OPTIONS:-}"
# First the check of the check: the sanitizer must run here, stay silent on a loop whose
# iterations keep to their own element, and report one whose iterations read their neighbour's.
sanitized_probe "$BUILD" "$ROOT/tests/race/probe.cpp" "$BUILD/race_probe" "${TSAN[@]}"
MOTE_EMULATION_LOOPS=threads probe_must_pass device_race_check "$BUILD/race_probe"
MOTE_EMULATION_LOOPS=threads probe_must_report device_race_check "ThreadSanitizer: data race" "$BUILD/race_probe" race
echo "race probe: ThreadSanitizer reports the race between neighbouring iterations, and nothing without it"
echo "== device tests under ThreadSanitizer, MOTE_EMULATION_LOOPS=threads"
MOTE_EMULATION_LOOPS=threads ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" -L device
