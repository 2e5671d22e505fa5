#!/usr/bin/env bash
# The project's front door on a Debian 12 machine.
#
#   bash scripts/dev.sh run    set up, build, and run the main job: a short version of the paper's
#                              Fig. 16 comparison (E2Coop, FFPSO, PPSO; front and side scenarios)
#   bash scripts/dev.sh test   set up, build, and run the whole test suite
#   bash scripts/dev.sh setup  set up and build only
#   bash scripts/dev.sh check  the deeper checks CI adds: the test suite under AddressSanitizer and
#                              UndefinedBehaviorSanitizer (build-asan/), cppcheck on the project's
#                              code, and each fuzz target for a bounded time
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
  cppcheck
  time perl                              # scripts/probe.sh: peak memory of a probe (GNU time)
  clang libclang-rt-14-dev               # scripts/fuzz.sh: clang++ and libFuzzer
  chromium                               # tests/browser: flight.html in a real browser
  slurmctld slurmd slurm-client munge    # tests/slurm: a single-node cluster (scripts/slurm_local.sh)
)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" = "install ok installed" ] || missing+=("$p")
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

# cppcheck over the project's own sources (not the examples' or tests' fixtures), warnings fail.
lint() {
  local includes=()
  for dir in framework/include planners/*/include plugins/e2coop_planners/include; do includes+=(-I "$dir"); done
  cppcheck --enable=warning,performance,portability --std=c++17 --language=c++ \
    --error-exitcode=1 --inline-suppr --quiet --suppress=missingIncludeSystem \
    "${includes[@]}" framework/src framework/app planners/*/src plugins
}

sanitize() {
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DE2COOP_SANITIZE=ON \
    -DE2COOP_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build build-asan -j "$jobs"
  # The installed-package check builds outside the tree without the sanitizers, and the probe scan
  # checks time and memory a sanitized binary cannot keep; both run in `test`.
  (cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
    LSAN_OPTIONS="suppressions=$here/tests/sanitizers/lsan.supp" \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --output-on-failure -j "$jobs" -E "install_and_examples|probe_scan")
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
      rm -rf "$build_dir/out/fig16_$scenario"  # a fresh comparison each time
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
  check)
    install_missing
    lint
    sanitize
    if [ -f scripts/fuzz.sh ]; then bash scripts/fuzz.sh "${FUZZ_SECONDS:-20}"; fi
    ;;
  *)
    echo "usage: bash scripts/dev.sh [run|test|setup|check]" >&2
    exit 2
    ;;
esac
