#!/usr/bin/env bash
# mote-bench refuses bad input before it measures anything: exit 2, a message naming the option or
# the key and what was expected, and no JSON written. ctest: bench_bad_input.
#   bash bench/check_bad_input.sh build/bench/mote-bench
set -u
bench=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail=0
n=0
check() {  # check EXPECTED-MESSAGE ARGS...
  local want=$1 out rc
  shift
  n=$((n + 1))
  out=$("$bench" "$@" --no-stream --json "$dir/bench.json" 2>&1)
  rc=$?
  if ((rc != 2)); then
    echo "mote-bench $*: exit $rc, expected 2: $out"
    fail=1
  elif [[ $out != *"$want"* ]]; then
    echo "mote-bench $*: no \"$want\" in: $out"
    fail=1
  elif [[ -e $dir/bench.json ]]; then
    echo "mote-bench $*: wrote $dir/bench.json on bad input"
    fail=1
  fi
}
check "unknown key 'dust.KK' (did you mean 'dust.K'?)" --set dust.KK=1
check "key 'setup.nx' must be >= 4, got 3" --set setup.nx=3
check "--n 'abc': expected a positive number" --n abc
check "--n '0.5': expected a count >= 1" --n 0.5
check "--steps '1.5': expected a whole number >= 1" --steps 1.5
check "--hfact 'x': expected a positive number" --hfact x
check "--mhd runs the 3D slab" --mhd --dim 2
check "command line: key 'visc.alpha_min' = 2 must be <= visc.alpha_max = 1" --set visc.switch=morris_monaghan --set visc.alpha_min=2
check "unknown option '--bogus'" --bogus
((fail == 0)) && echo "bench_bad_input: $n refusals, each with exit 2, its reason and no JSON"
exit $fail
