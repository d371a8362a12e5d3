#!/usr/bin/env bash
# The float build (MOTE_USE_FLOAT=ON) as mote-study makes and uses it: the study configures and
# builds its float twin (BUILD/float: the CPU backends only, since the device backend is double
# precision) and runs the quick dusty-wave study's float candidates in it through --worker, in
# interleaved rounds like the double ones. Every float candidate must run (status ok, a finite
# error); and a float build asked for the device backend must stop at configure time, saying why.
# Then the test suite in a float build of its own (BUILD/float-tests), on the serial space (every
# test body the same once; the parallel spaces' instances are the double run's), label "long"
# excluded: it must pass, with the float bounds the tests state and the skips they give reasons
# for. Needs the main build (scripts/run_tests.sh makes it).
#
#   bash scripts/float_check.sh      env: MOTE_BUILD_DIR (build), MOTE_JOBS
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MOTE_BUILD_DIR:-$ROOT/build}"
JOBS="${MOTE_JOBS:-$(nproc 2>/dev/null || echo 2)}"
OUT="$BUILD/float-check"
cmake --build "$BUILD" -j"$JOBS" --target mote-study > /dev/null

log=$("$BUILD/apps/mote-study" dustywave_K100 --quick --precision float --fresh --backend serial --out "$OUT" 2>&1) || {
  echo "$log"
  echo "float_check: mote-study failed" >&2
  exit 1
}
csv="$OUT/results.csv"
total=$(grep -c '^[a-z_]*,[A-Za-z0-9]*,float,' "$csv" || true)
ok=$(grep -c '^[a-z_]*,[A-Za-z0-9]*,float,[0-9]*,ok,' "$csv" || true)
if ((total == 0 || ok != total)); then
  echo "$log"
  echo "float_check: $ok of $total float candidates ran (build log: $BUILD/float-build.log)" >&2
  exit 1
fi
grep -q "round 3 of 3: $total configurations again" <<< "$log" || {
  echo "$log"
  echo "float_check: the float candidates were not measured again in rounds 2 and 3" >&2
  exit 1
}
echo "$log" | grep -E '^\[ *[0-9]+/' | tail -n 3

refused="$(mktemp -d)"
trap 'rm -rf "$refused"' EXIT
if msg=$(cmake -S "$ROOT" -B "$refused" -DMOTE_USE_FLOAT=ON -DMOTE_DEVICE_EMULATION=ON -DMOTE_ENABLE_CUDA=OFF 2>&1); then
  echo "float_check: a float build with the device emulation configured; it should have been refused" >&2
  exit 1
fi
# cmake folds the message's lines
grep -q "the device backend is written for double precision" <<< "$(tr -s ' \n' '  ' <<< "$msg")" || {
  echo "$msg"
  echo "float_check: the refusal of a float device build does not say why" >&2
  exit 1
}

TESTS="$BUILD/float-tests"
if [[ ! -f "$TESTS/CMakeCache.txt" ]]; then
  cmake -S "$ROOT" -B "$TESTS" -DCMAKE_BUILD_TYPE=Release -DMOTE_USE_FLOAT=ON -DMOTE_BUILD_TESTS=ON \
    -DMOTE_BUILD_BENCH=OFF > "$TESTS.log" 2>&1 || { cat "$TESTS.log"; echo "float_check: configure failed" >&2; exit 1; }
fi
cmake --build "$TESTS" -j"$JOBS" >> "$TESTS.log" 2>&1 || {
  tail -n 60 "$TESTS.log"
  echo "float_check: the float test build failed (log: $TESTS.log)" >&2
  exit 1
}
ctest --test-dir "$TESTS" --output-on-failure -j"$JOBS" -LE long -E '/(threads|openmp)_x[0-9]' > "$TESTS/ctest.log" 2>&1 || {
  grep -E -B2 -A30 'Failure|\(Failed\)' "$TESTS/ctest.log" | tail -n 200
  echo "float_check: the test suite fails in the float build (log: $TESTS/ctest.log)" >&2
  exit 1
}
grep -E '^[0-9]+% tests passed|Total Test time' "$TESTS/ctest.log"
echo "float_check: $(grep -c '(Skipped)' "$TESTS/ctest.log" || true) skipped (the device tests; in float, the waves that it does not resolve)"
echo "float_check: the float twin builds and its $total candidates run; a float device build is refused;"
echo "float_check: the test suite passes in a float build (serial space)"
