#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine (run as root):
#   ./build.sh main   install what is missing, build, run the default study (`silodem`)
#   ./build.sh test   install what is missing, build, run the test suite
#   ./build.sh deps | build   just that step
set -euo pipefail
cd "$(dirname "$0")"
what=${1:-main}
build_dir=${SILODEM_BUILD_DIR:-build}
jobs=${SILODEM_JOBS:-$(nproc)}

# lammps: the benchmark against LAMMPS; clang: the fuzz targets (fuzz/run.sh); chromium: the test
# that opens the report pages in a real browser (tests/render/test_browser.cpp).
packages=(cmake g++ make pkg-config libvtk9-dev libosmesa6-dev libeigen3-dev libcli11-dev
          nlohmann-json3-dev libgtest-dev lammps clang chromium)

deps() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "installing: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update
    apt-get install -y "${missing[@]}"
  fi
}

build() {
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
  cmake --build "$build_dir" -j "$jobs"
}

case "$what" in
  deps) deps ;;
  build) deps; build ;;
  main) deps; build; "$build_dir/app/silodem" ;;
  test) deps; build; ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" ;;
  *) echo "usage: $0 main|test|deps|build" >&2; exit 2 ;;
esac
