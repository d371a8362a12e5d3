#!/usr/bin/env bash
# Sets up and builds Mote (scripts/setup.sh), then runs the main job: the Sod shock tube with
# mote-sod, which writes snapshots, a density/velocity/pressure profile CSV against the exact
# solution and a PNG plot (drawn by /usr/bin/python3 scripts/plot_profile.py) to out/sod.
#
#   bash scripts/run_main.sh [extra mote-sod arguments, e.g. key=value scene overrides]
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${MOTE_BUILD_DIR:-$ROOT/build}"
OUT_DIR="$ROOT/out/sod"
cd "$ROOT"

bash "$ROOT/scripts/setup.sh"

printf '\n==== [main] Sod shock tube: %s --out %s ====\n' "$BUILD_DIR/apps/mote-sod" "$OUT_DIR"
if [[ ! -x "$BUILD_DIR/apps/mote-sod" ]]; then
  echo "error: $BUILD_DIR/apps/mote-sod was not built" >&2
  exit 1
fi
mkdir -p "$OUT_DIR"
"$BUILD_DIR/apps/mote-sod" --out "$OUT_DIR" "$@"

printf '\n==== [main] results in %s ====\n' "$OUT_DIR"
ls -l "$OUT_DIR"
shopt -s nullglob
for f in "$OUT_DIR"/*.csv "$OUT_DIR"/*.png; do
  echo "  $f"
done
