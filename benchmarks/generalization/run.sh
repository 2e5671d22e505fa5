#!/usr/bin/env bash
# Runs every family of the generalization suite (benchmarks/generalization/README.md) into
# results/generalization/<family>/ and writes results/generalization/tables.md.
#   bash benchmarks/generalization/run.sh [BUILD_DIR [BENCH_OPTION...]]     (default build/)
# BENCH_OPTIONs go to every `e2coop bench` (e.g. --runs 1 --jobs 2); GEN_OUT=DIR writes elsewhere
# than results/generalization. A family's previous results are removed first.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$here/build}"
[ $# -gt 0 ] && shift
bin="$(cd "$build" && pwd)/bin/e2coop"
[ -x "$bin" ] || { echo "run.sh: no $bin (build first, or pass BUILD_DIR)" >&2; exit 2; }
if [ -n "${GEN_OUT:-}" ]; then mkdir -p "$GEN_OUT"; out="$(cd "$GEN_OUT" && pwd)"; else out=results/generalization; fi
cd "$here"
py=/usr/bin/python3
families=(speed_angle overtaking formation_radius cruise_speed swarm_size d_obs obstacle_radius
          several_obstacles buildings vehicle)
mkdir -p "$out"
timings="$out/timings.txt"
: > "$timings"
for f in "${families[@]}"; do
  rm -rf "${out:?}/$f"
  t0=$(date +%s.%N)
  "$bin" bench "benchmarks/generalization/$f.yaml" --out "$out/$f" "$@" | tee "$out/$f.txt"
  t1=$(date +%s.%N)
  awk -v f="$f" -v a="$t0" -v b="$t1" 'BEGIN { printf "%-18s %6.1f s\n", f, b - a }' | tee -a "$timings"
done
"$py" benchmarks/generalization/tables.py "$out"
echo "run.sh: tables in $out/tables.md, timings in $timings"
