#!/usr/bin/env bash
# The project's front door on a Debian 12 machine.
#
#   bash scripts/dev.sh run    set up, build, and run the main job: a short version of the paper's
#                              Fig. 16 comparison (E2Coop, FFPSO, PPSO; front and side scenarios)
#   bash scripts/dev.sh test   set up, build, and run the whole test suite
#   bash scripts/dev.sh setup  set up and build only
#
# Set-up installs the Debian packages the project needs only when some are missing (so it is fast
# when all are present), then configures and builds into build/ (BUILD_DIR overrides).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
build_dir="${BUILD_DIR:-build}"
jobs="$(nproc 2>/dev/null || echo 2)"

packages=(
  cmake g++ make
  libompl-dev ompl-demos                 # OMPL 1.5, ompl_benchmark_statistics
  libboost-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev  # OMPL's CMake config lists these
  libfcl-dev libeigen3-dev libyaml-cpp-dev
  libgtest-dev libbenchmark-dev
  python3 python3-matplotlib sqlite3
)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "dev.sh: installing ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
}

build() {
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build_dir" -j "$jobs"
}

case "${1:-run}" in
  setup)
    install_missing
    build
    ;;
  run)
    install_missing
    build
    for scenario in front side; do
      echo
      "$build_dir/bin/e2coop" bench "benchmarks/paper/fig16_$scenario.yaml" --runs 3 --plot \
        --out "$build_dir/out/fig16_$scenario"
    done
    ;;
  test)
    install_missing
    build
    cd "$build_dir"
    ctest --output-on-failure -j "$jobs"
    ;;
  *)
    echo "usage: bash scripts/dev.sh [run|test|setup]" >&2
    exit 2
    ;;
esac
