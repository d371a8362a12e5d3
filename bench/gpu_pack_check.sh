#!/usr/bin/env bash
# Checks that a GPU pack (bench/gpu_pack.sh) runs on a machine that has nothing of Mote's: packs
# the CUDA build BUILD, unpacks the archive into a bare root holding only the C library's own
# files (libc, libm, libdl, libpthread, librt, libresolv and the loader), and runs each program
# there through the loader with the pack's lib/ and lib/fallback/ as its library path:
#   test_device, test_device_step   exit 0 (no driver in that root: the device tests skip);
#   mote-bench --backend cuda       refuses with "no usable device";
#   mote-gpu-bench                  refuses with "no usable GPU".
# A library that the pack lacks stops the program at load time, so the check fails. Needs root
# (chroot); exits 77 (ctest's skip) where chroot is refused.
#
#   bash bench/gpu_pack_check.sh BUILD
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="$(cd "${1:?usage: gpu_pack_check.sh BUILD}" && pwd)"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
R="$WORK/root"
mkdir -p "$R/tmp"
if ! chroot "$R" /nonexistent 2> "$WORK/chroot.err" && grep -qi "permitted\|denied" "$WORK/chroot.err"; then
  echo "gpu_pack_check: chroot is refused here ($(cat "$WORK/chroot.err")): skipped"
  exit 77
fi

bash "$ROOT/bench/gpu_pack.sh" --build-dir "$BUILD" "$WORK/pack.tar.gz" > "$WORK/pack.log" 2>&1 ||
  { cat "$WORK/pack.log"; exit 1; }
# the C library's own files, from the host's loader and libc
while read -r path; do
  mkdir -p "$R$(dirname "$path")"
  cp -L "$path" "$R$path"
done < <(ldd /bin/sh | awk '{for (i = 1; i <= NF; ++i) if ($i ~ /^\//) print $i}' | sort -u)
libdir="$(dirname "$(ldd /bin/sh | awk '$1 ~ /^libc\.so/ {print $3}')")"
for l in libm.so.6 libdl.so.2 libpthread.so.0 librt.so.1 libresolv.so.2; do
  [ -e "$libdir/$l" ] && cp -L "$libdir/$l" "$R$libdir/$l"
done
loader="$(ldd /bin/sh | awk '$1 ~ /^\/.*ld-linux/ {print $1}')"
tar -xzf "$WORK/pack.tar.gz" -C "$R"
P=/mote-gpu-pack
# run NAME ARGS...: one program of the pack in the bare root; its output in $WORK/NAME.log
run() {
  local name="$1"
  shift
  chroot "$R" "$loader" --library-path "$P/lib:$P/lib/fallback" "$P/bin/$name" "$@" > "$WORK/$name.log" 2>&1
}
fail=0
for t in test_device test_device_step; do
  if run "$t"; then
    echo "$t: exit 0 ($(grep -c '^\[  SKIPPED \]' "$WORK/$t.log" || true) skipped lines)"
  else
    echo "$t: FAILED in the bare root"
    tail -20 "$WORK/$t.log"
    fail=1
  fi
done
run mote-bench --backend cuda --n 1000 --steps 1 --repeats 1 --no-stream --json /tmp/b.json || true
if grep -q "no usable device" "$WORK/mote-bench.log"; then
  echo "mote-bench: loads, and refuses backend cuda without a driver"
else
  echo "mote-bench: no refusal in the bare root:"
  tail -20 "$WORK/mote-bench.log"
  fail=1
fi
run mote-gpu-bench --n 1000 || true
if grep -q "no usable GPU" "$WORK/mote-gpu-bench.log"; then
  echo "mote-gpu-bench: loads, and refuses without a driver"
else
  echo "mote-gpu-bench: no refusal in the bare root:"
  tail -20 "$WORK/mote-gpu-bench.log"
  fail=1
fi
sed -n '/^glibc/p' "$WORK/pack.log"
echo "pack: $(stat -c %s "$WORK/pack.tar.gz") bytes"
[ "$fail" = 0 ] && echo "gpu_pack_check: passed"
exit "$fail"
