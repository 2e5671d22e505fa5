#!/usr/bin/env bash
# Fuzzes the user-file loaders (scenario with --set overrides, planner configuration, benchmark
# file with its matrix) and the `--set` arguments (fuzz_set) with libFuzzer under ASan and UBSan.
#
#   bash scripts/fuzz.sh [SECONDS_PER_TARGET]     default 20 s per target (CI); longer by hand
#   FUZZ_RUNS=1000000 bash scripts/fuzz.sh       a number of executions per target instead of a time
#   FUZZ_TARGETS="fuzz_set fuzz_scenario" ...    only these targets
#
# Configures a separate clang build (FUZZ_BUILD_DIR, default build-fuzz/) of the project with
# -DE2COOP_FUZZ=ON and the sanitizers plus coverage on every target, builds fuzz_scenario,
# fuzz_planner_config, fuzz_bench_spec and fuzz_set, and runs each from the seeds in
# fuzz/corpus/<target>/ and the past findings in fuzz/regressions/<target>/. Exits 1 on any finding: a crash, a sanitizer
# report, an exception other than a one-line InputError, a hang (-timeout) or an allocation past
# -rss_limit_mb. The input that did it is left in FUZZ_BUILD_DIR/artifacts/<target>/: add it to
# fuzz/regressions/<target>/ under a name saying what it exercises (tests/test_fuzz_regressions.cpp
# replays that folder in the normal build) and fix the loader.
#
# Needs clang++ and libFuzzer (Debian: clang, libclang-rt-14-dev; scripts/dev.sh installs them).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
seconds="${1:-20}"
build_dir="${FUZZ_BUILD_DIR:-build-fuzz}"
case "$build_dir" in /*) ;; *) build_dir="$here/$build_dir" ;; esac
jobs="$(nproc 2>/dev/null || echo 2)"
targets=(fuzz_scenario fuzz_planner_config fuzz_bench_spec fuzz_set)
if [ -n "${FUZZ_TARGETS:-}" ]; then
  read -r -a chosen <<<"$FUZZ_TARGETS"
  for t in "${chosen[@]}"; do
    case " ${targets[*]} " in *" $t "*) ;; *) echo "fuzz.sh: FUZZ_TARGETS: unknown target '$t' (one of ${targets[*]})" >&2; exit 2 ;; esac
  done
  targets=("${chosen[@]}")
fi
run_budget="${FUZZ_RUNS:-}"
if [ -n "$run_budget" ] && { ! [[ "$run_budget" =~ ^[0-9]+$ ]] || [ "$run_budget" -lt 1 ]; }; then
  echo "fuzz.sh: FUZZ_RUNS: expected a positive number of executions, got '$run_budget'" >&2
  exit 2
fi

if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -lt 1 ]; then
  echo "usage: bash scripts/fuzz.sh [SECONDS_PER_TARGET]" >&2
  exit 2
fi

cxx="${CXX_FUZZ:-$(command -v clang++ || command -v clang++-14 || true)}"
if [ -z "$cxx" ]; then
  echo "fuzz.sh: clang++ not found (Debian: apt-get install clang libclang-rt-14-dev)" >&2
  exit 2
fi
if ! echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' |
    "$cxx" -x c++ -fsanitize=fuzzer - -o /dev/null 2>/dev/null; then
  echo "fuzz.sh: $cxx cannot link libFuzzer (Debian: apt-get install libclang-rt-14-dev)" >&2
  exit 2
fi

# The whole project instrumented: coverage for libFuzzer and the sanitizers in the framework too.
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
source_dir="$here"
if ! grep -q E2COOP_FUZZ CMakeLists.txt; then
  # The root does not add fuzz/ yet: a wrapper project adds the project, then fuzz/.
  source_dir="$build_dir/wrapper"
  mkdir -p "$source_dir"
  cat >"$source_dir/CMakeLists.txt" <<EOF
cmake_minimum_required(VERSION 3.16)
project(e2coop_fuzz_wrapper LANGUAGES CXX)
add_subdirectory("$here" e2coop)
add_subdirectory("$here/fuzz" fuzz)
EOF
fi
fuzz_bin="$build_dir/fuzz"  # fuzz/'s binary folder either way
# A build folder configured from the other source (wrapper or root) is configured anew.
if [ -f "$build_dir/CMakeCache.txt" ] &&
    ! grep -qxF "CMAKE_HOME_DIRECTORY:INTERNAL=$source_dir" "$build_dir/CMakeCache.txt"; then
  rm -rf "$build_dir/CMakeCache.txt" "$build_dir/CMakeFiles"
fi
cmake -S "$source_dir" -B "$build_dir" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DCMAKE_CXX_FLAGS="$flags" -DE2COOP_FUZZ=ON \
  -DE2COOP_BUILD_TESTS=OFF -DE2COOP_BUILD_BENCHMARKS=OFF -DE2COOP_WARNINGS_AS_ERRORS=OFF \
  >"$build_dir.configure.log" 2>&1 || { cat "$build_dir.configure.log" >&2; exit 1; }
cmake --build "$build_dir" --target "${targets[@]}" -j "$jobs"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=()
for target in "${targets[@]}"; do
  name="${target#fuzz_}"
  work="$build_dir/corpus/$name"          # grows across runs; the seeds in fuzz/ stay as they are
  artifacts="$build_dir/artifacts/$name/"
  rm -rf "$artifacts"                     # only this run's findings
  mkdir -p "$work" "$artifacts"
  inputs=("$work" "fuzz/corpus/$name")
  [ -d "fuzz/regressions/$name" ] && inputs+=("fuzz/regressions/$name")
  dict=()
  [ -f "fuzz/dictionaries/$name.dict" ] && dict=("-dict=fuzz/dictionaries/$name.dict")
  log="$build_dir/$target.log"
  budget=(-max_total_time="$seconds")
  what="${seconds} s"
  if [ -n "$run_budget" ]; then
    budget=(-runs="$run_budget")
    what="$run_budget runs"
  fi
  echo "fuzz.sh: $target for $what (log: $log)"
  status=0
  "$fuzz_bin/$target" "${inputs[@]}" "${dict[@]}" "${budget[@]}" -timeout=5 \
    -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 -artifact_prefix="$artifacts" \
    >"$log" 2>&1 || status=$?
  runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  speed="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)"
  if [ "$status" -ne 0 ]; then
    echo "fuzz.sh: $target FAILED (exit $status) after ${runs:-?} runs; from its log:" >&2
    grep -E 'contract violated|ERROR|SUMMARY|^ +#[0-9]+ .* in e2coop::' "$log" | head -30 >&2 || true  # head may close the pipe first
    ls -1 "$artifacts" | sed "s|^|fuzz.sh:   input: $artifacts|" >&2
    failed+=("$target")
  else
    echo "fuzz.sh: $target ok: ${runs:-?} runs, ${speed:-?} exec/s, corpus $(ls "$work" | wc -l)"
  fi
done

if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: findings in ${failed[*]}" >&2
  exit 1
fi
echo "fuzz.sh: ${#targets[@]} targets, ${what} each, no finding"
