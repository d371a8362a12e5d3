#!/usr/bin/env bash
# Sets up and builds Mote (scripts/setup.sh), then runs the test suite except the tests
# labelled "long". Exits with ctest's status.
#
#   bash scripts/run_tests.sh [extra ctest arguments, e.g. -R config]
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${MOTE_BUILD_DIR:-$ROOT/build}"
JOBS="${MOTE_JOBS:-$(nproc 2>/dev/null || echo 2)}"
cd "$ROOT"

bash "$ROOT/scripts/setup.sh"

printf '\n==== [tests] ctest in %s (-j%s, excluding label "long") ====\n' "$BUILD_DIR" "$JOBS"
rc=0
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$JOBS" -LE long "$@" || rc=$?
if ((rc == 0)); then
  printf '\n==== [tests] all tests passed ====\n'
else
  printf '\n==== [tests] FAILED (ctest exit status %s) ====\n' "$rc"
fi
exit "$rc"
