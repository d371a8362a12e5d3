# Shared by scripts/device_race_check.sh and scripts/memory_ub_check.sh (sourced, not run): clang
# and its sanitizer runtimes, the device emulation built with a sanitizer, and the probes that show
# a sanitizer works here. scripts/memory_ub_check.sh, which builds the whole tree its own way, uses
# need_clang and the probe functions only. The caller sets ROOT and JOBS.

# need_clang NAME: installs clang, its OpenMP runtime and its sanitizer runtimes when missing (as
# root; otherwise says what to install and stops).
need_clang() {
  local name="$1" p
  local missing=()
  for p in clang libomp-dev libclang-rt-dev; do
    [[ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)" == "install ok installed" ]] || missing+=("$p")
  done
  ((${#missing[@]})) || return 0
  if [[ "$(id -u)" != 0 ]]; then
    echo "$name: missing ${missing[*]}; install as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
  DEBIAN_FRONTEND=noninteractive apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
}

# sanitized_emulation_build BUILD FLAG...: the emulation (MOTE_DEVICE_EMULATION, OpenMP off) with
# FLAG... on every compile and link, in BUILD; builds the two device test programs only.
sanitized_emulation_build() {
  local build="$1"
  shift
  cmake -S "$ROOT" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMOTE_ENABLE_CUDA=OFF -DMOTE_ENABLE_CUDA_CHECK=OFF \
        -DMOTE_DEVICE_EMULATION=ON -DMOTE_ENABLE_OPENMP=OFF \
        "-DCMAKE_CXX_FLAGS=$*" "-DCMAKE_EXE_LINKER_FLAGS=$*" "-DCMAKE_SHARED_LINKER_FLAGS=$*" > /dev/null
  cmake --build "$build" -j"$JOBS" --target test_device test_device_step
}

# sanitized_probe BUILD SOURCE OUT FLAG...: SOURCE compiled with FLAG... against BUILD's device and
# core libraries, as the program OUT.
sanitized_probe() {
  local build="$1" src="$2" out="$3"
  shift 3
  local cxx
  cxx="$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")"
  "$cxx" -std=c++17 -O1 -g -Wall -Wextra "$@" "$src" -I"$ROOT/backends/include" -I"$build/backends/include" \
    -I"$ROOT/core/include" "$build/backends/libmote_device.a" "$build/core/libmote_core.a" -lpthread -o "$out"
}

# probe_must_pass NAME PROGRAM ARG...: PROGRAM ARG... exits 0 with no report, or the script stops.
probe_must_pass() {
  local name="$1" prog="$2"
  shift 2
  "$prog" "$@" > "$prog.log" 2>&1 || { cat "$prog.log"; echo "$name: the sanitizer fails a probe that is clean: $prog $* (above)"; exit 1; }
}

# probe_must_report NAME REPORT PROGRAM ARG...: PROGRAM ARG... exits 66 (the sanitizers' exitcode
# here) with "REPORT" in its output, or the script stops.
probe_must_report() {
  local name="$1" report="$2" prog="$3"
  shift 3
  local rc=0
  "$prog" "$@" > "$prog.log" 2>&1 || rc=$?
  if [ "$rc" != 66 ] || ! grep -q "$report" "$prog.log"; then
    cat "$prog.log"
    echo "$name: the probe $prog $* did not give \"$report\" and exit 66 (exit $rc)"
    exit 1
  fi
}
