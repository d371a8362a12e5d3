#!/usr/bin/env bash
# Two mote-bench builds in interleaved rounds (A B A B ...), for comparing builds on machines whose
# speed drifts between minutes (the 2-core VMs of bench/README.md moved by up to 1.5x from one
# round to the next, so only neighbouring runs compare). Each run writes its JSON record; the
# script prints every round's updates/s and the ratio B/A, then the min / median / max of each and
# of the ratios, and with -t how many rounds of each reach a target rate.
#
#   bench/interleave.sh [-r ROUNDS] [-t TARGET] BENCH_A BENCH_B [-- mote-bench arguments]
#
# e.g. the issue-6 slab against 5x Phantom's upper figure, a build of the commit before against
# this one:
#   OMP_WAIT_POLICY=passive bench/interleave.sh -r 5 -t 6.15e5 /tmp/old/mote-bench build/bench/mote-bench \
#       -- --mhd --n 113664 --threads 2 --no-stream --repeats 5
# BENCH_A and BENCH_B may be the same binary (the spread of one build). Every run's output and
# JSON are kept in the folder printed at the start.
set -euo pipefail

rounds=3
target=""
usage() { awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0" >&2; exit 2; }  # the header above
while getopts "r:t:h" opt; do
  case $opt in
    r) rounds=$OPTARG ;;
    t) target=$OPTARG ;;
    *) usage ;;
  esac
done
shift $((OPTIND - 1))
[ $# -ge 2 ] || usage
a=$1 b=$2
shift 2
if [ $# -gt 0 ]; then
  [ "$1" = "--" ] || { echo "interleave.sh: expected -- before the mote-bench arguments, got '$1'" >&2; exit 2; }
  shift
fi
for bin in "$a" "$b"; do
  [ -x "$bin" ] || { echo "interleave.sh: '$bin' is not an executable mote-bench" >&2; exit 2; }
done
case $rounds in '' | *[!0-9]* | 0) echo "interleave.sh: -r wants a positive number of rounds, got '$rounds'" >&2; exit 2 ;; esac

# any Python 3 will do (the JSON module is in its standard library)
py=$(command -v python3 || true)
[ -n "$py" ] || py=/usr/bin/python3
out=$(mktemp -d "${TMPDIR:-/tmp}/interleave.XXXXXX")
echo "interleave: $rounds rounds; A = $a, B = $b; mote-bench $*; records in $out"

for ((k = 1; k <= rounds; ++k)); do
  for side in A B; do
    bin=$a
    [ $side = B ] && bin=$b
    if ! "$bin" "$@" --json "$out/$side$k.json" > "$out/$side$k.log" 2>&1; then
      echo "interleave.sh: round $k, $side ($bin) failed; its output is in $out/$side$k.log" >&2
      tail -5 "$out/$side$k.log" >&2
      exit 1
    fi
  done
done

"$py" - "$out" "$rounds" "$target" <<'EOF'
import json, statistics, sys
out, rounds, target = sys.argv[1], int(sys.argv[2]), sys.argv[3]
def rate(side, k):
    r = json.load(open(f"{out}/{side}{k}.json"))["results"]
    if len(r) != 1:
        sys.exit(f"interleave.sh: {out}/{side}{k}.json holds {len(r)} results; give mote-bench one configuration")
    return r[0]["updates_per_s"]
A = [rate("A", k) for k in range(1, rounds + 1)]
B = [rate("B", k) for k in range(1, rounds + 1)]
R = [b / a for a, b in zip(A, B)]
for k, (a, b, q) in enumerate(zip(A, B, R), 1):
    print(f"round {k}: A {a:.3e}  B {b:.3e}  B/A {q:.3f}")
def span(v, f):
    return f"min {f(min(v))}  median {f(statistics.median(v))}  max {f(max(v))}"
sci = lambda x: f"{x:.3e}"
print(f"A   updates/s: {span(A, sci)}")
print(f"B   updates/s: {span(B, sci)}")
print(f"B/A          : {span(R, lambda x: f'{x:.3f}')}  (B faster in {sum(q > 1 for q in R)} of {rounds})")
if target:
    t = float(target)
    print(f"at or above {t:.3e}: A in {sum(x >= t for x in A)} of {rounds}, B in {sum(x >= t for x in B)} of {rounds}")
EOF
