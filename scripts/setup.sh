#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine for Mote and builds it (Release, in build/).
# Idempotent: packages are installed only when missing, and an existing build/ is reused,
# so a second run only rebuilds what changed.
#
#   bash scripts/setup.sh            # from anywhere; the repository root is found from this file
#
# Environment: MOTE_BUILD_DIR (default <repo>/build), MOTE_JOBS (default $(nproc)),
# MOTE_CMAKE_ARGS (extra arguments for the first configure, e.g. "-DMOTE_NATIVE=OFF"),
# MOTE_SKIP_APT=1 (never call apt-get; fail if something is missing).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${MOTE_BUILD_DIR:-$ROOT/build}"
JOBS="${MOTE_JOBS:-$(nproc 2>/dev/null || echo 2)}"

step() { printf '\n==== [setup] %s ====\n' "$*"; }

PACKAGES=(
  build-essential cmake git pkg-config
  libeigen3-dev libhdf5-dev hdf5-tools libtomlplusplus-dev libcli11-dev
  libgtest-dev googletest
  python3-h5py python3-matplotlib python3-numpy
  splash
)

step "1/3 system packages (${#PACKAGES[@]} required)"
missing=()
for p in "${PACKAGES[@]}"; do
  status="$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)"
  if [[ "$status" != "install ok installed" ]]; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} == 0)); then
  echo "all packages already installed"
else
  echo "missing: ${missing[*]}"
  if [[ "${MOTE_SKIP_APT:-0}" == 1 ]]; then
    echo "error: MOTE_SKIP_APT=1 but packages are missing" >&2
    exit 1
  fi
  if [[ "$(id -u)" == 0 ]]; then
    SUDO=()
  elif command -v sudo >/dev/null 2>&1; then
    SUDO=(sudo)
  else
    echo "error: not root and sudo is not available; install as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update
  "${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
fi

step "2/3 configure (Release) in $BUILD_DIR"
if [[ -f "$BUILD_DIR/CMakeCache.txt" ]]; then
  # Existing build directory: re-run CMake with its cached settings (cheap when nothing changed).
  cmake -S "$ROOT" -B "$BUILD_DIR"
else
  # shellcheck disable=SC2086
  cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release ${MOTE_CMAKE_ARGS:-}
fi

step "3/3 build with $JOBS jobs"
cmake --build "$BUILD_DIR" --parallel "$JOBS"

step "done: Mote built in $BUILD_DIR"
