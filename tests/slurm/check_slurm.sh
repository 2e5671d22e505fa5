#!/usr/bin/env bash
# ctest slurm_cluster (issue 18): a bench and a campaign through `--slurm` on a single-node Slurm
# cluster started for the test (scripts/slurm_local.sh, which installs slurm and munge when they
# are missing), compared with the same runs made locally; then a resubmission after a lost shard.
#
#   bash tests/slurm/check_slurm.sh BUILD_DIR
#
# Stops the daemons it started and removes its files, also when it fails.
set -euo pipefail

build=$(cd "$1" && pwd)
source_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
e2coop=$build/bin/e2coop
compare=(/usr/bin/python3 "$source_dir/tests/slurm/compare_results.py")
work=$(mktemp -d /tmp/e2coop-slurm-test.XXXXXX)
cluster=$work/cluster
# A port of its own, so that a cluster someone runs on the default ports is left alone.
export E2COOP_SLURM_PORT=$((20000 + $$ % 20000 * 2 % 20000))

# Without Slurm and munge, and not root to install them, the test cannot run: skipped (77).
if [ "$(id -u)" -ne 0 ]; then
  for c in slurmctld slurmd sbatch munged mungekey; do
    command -v "$c" >/dev/null 2>&1 || { echo "check_slurm: skipped: no $c, and not root to install it"; exit 77; }
  done
fi

cleanup() {
  bash "$source_dir/scripts/slurm_local.sh" stop "$cluster" >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT

fail() {
  echo "check_slurm: FAIL: $*" >&2
  for f in "$work"/*/slurm/*.out; do
    [ -f "$f" ] && { echo "--- $f" >&2; tail -n 20 "$f" >&2; }
  done
  exit 1
}

bash "$source_dir/scripts/slurm_local.sh" start "$cluster" >/dev/null
export SLURM_CONF=$cluster/slurm.conf
cd "$work"

# The job id after "merge job" in what --slurm printed.
merge_job() { sed -n '/merge job [0-9]/{s/.*merge job \([0-9][0-9]*\).*/\1/p;q;}' "$1"; }

# Waits for job $1 to leave the queue (at most 600 s) and prints its final state.
wait_job() {
  local id=$1 state=""
  for _ in $(seq 600); do
    state=$(scontrol -o show job "$id" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
    case "$state" in
      COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | PREEMPTED) break ;;
    esac
    sleep 1
  done
  echo "$state"
}

cat >small.yaml <<SPEC_END
name: slurm_small
scenario: $source_dir/benchmarks/scenarios/obstacle_in_front.yaml
config: $source_dir/benchmarks/planners.yaml
planners: [E2Coop, PPSO]
runs: 2
seed: 5
sweep:
  obstacles[0].speed: [0, 3, 6, 9]
SPEC_END

# --- bench: local, then through Slurm with 3 tasks for 4 points (one task runs two).
"$e2coop" bench small.yaml --out local_bench --jobs 2 >local_bench.txt 2>&1 \
  || fail "the local bench failed: $(tail -n 3 local_bench.txt)"
"$e2coop" bench small.yaml --out cluster_bench --slurm --tasks 3 >submit_bench.txt 2>&1 \
  || fail "bench --slurm failed: $(cat submit_bench.txt)"
grep -q "array job [0-9]* (3 tasks" submit_bench.txt || fail "no array job of 3 tasks: $(cat submit_bench.txt)"
id=$(merge_job submit_bench.txt)
[ -n "$id" ] || fail "no merge job id in: $(cat submit_bench.txt)"
state=$(wait_job "$id")
[ "$state" = COMPLETED ] || fail "bench merge job $id ended $state"
[ "$(ls cluster_bench/logs/*.log | wc -l)" -eq 4 ] || fail "not 4 logs: $(ls cluster_bench/logs)"
[ "$(ls cluster_bench/slurm/task-*.out | wc -l)" -eq 3 ] || fail "not 3 task outputs"
[ -s cluster_bench/report.html ] || fail "no report.html"
[ "$(ls cluster_bench/figures/*.png | wc -l)" -ge 4 ] || fail "no figures: $(ls cluster_bench)"
[ "$(ls -d cluster_bench/flights/*/ | wc -l)" -eq 8 ] || fail "not 8 flight views"
"${compare[@]}" bench local_bench cluster_bench || fail "the Slurm bench differs from the local one"

# --- a lost shard: one log and the results gone; the same command again flies only that point.
kept() { stat -c '%n %i %Y' cluster_bench/logs/slurm_small_000[013]*.log; }
before=$(kept)
rm cluster_bench/logs/slurm_small_0002*.log cluster_bench/results.db cluster_bench/summary.csv
"$e2coop" bench small.yaml --out cluster_bench --slurm --tasks 3 >resubmit_bench.txt 2>&1 \
  || fail "resubmitting failed: $(cat resubmit_bench.txt)"
id=$(merge_job resubmit_bench.txt)
state=$(wait_job "$id")
[ "$state" = COMPLETED ] || fail "the resubmitted merge job $id ended $state"
[ "$(kept)" = "$before" ] || fail "the resubmission rewrote logs it had: $(kept)"
[ -s cluster_bench/logs/slurm_small_0002*.log ] || fail "the lost point was not flown again"
"${compare[@]}" bench local_bench cluster_bench || fail "the resubmitted bench differs"

# --- a script-only submission writes the scripts and submits nothing.
jobs_before=$(squeue -h | wc -l)
"$e2coop" bench small.yaml --out scripts_only --slurm --tasks 2 --slurm-script-only \
  --slurm-opt=--time=10:00 >script_only.txt 2>&1 || fail "--slurm-script-only failed"
grep -q '^#SBATCH --array="1-2"$' scripts_only/slurm/tasks.sbatch || fail "no --array=1-2 line"
grep -q '^#SBATCH --time="10:00"$' scripts_only/slurm/merge.sbatch || fail "no --slurm-opt line"
[ "$(squeue -h | wc -l)" -eq "$jobs_before" ] || fail "--slurm-script-only submitted a job"

# --- campaign: local, then through Slurm with 3 tasks.
campaign=(campaign --count 6 --seed 11 --planners E2Coop,PPSO)
"$e2coop" "${campaign[@]}" --out local_campaign --jobs 2 >local_campaign.txt 2>&1 \
  || fail "the local campaign failed: $(tail -n 3 local_campaign.txt)"
# Into a directory whose name has a space and a '%' (quoted for sbatch), with a set-up line.
out="cluster campaign %x"
"$e2coop" "${campaign[@]}" --out "$out" --slurm --tasks 3 --slurm-setup 'echo set-up ran' \
  >submit_campaign.txt 2>&1 || fail "campaign --slurm failed: $(cat submit_campaign.txt)"
id=$(merge_job submit_campaign.txt)
state=$(wait_job "$id")
[ "$state" = COMPLETED ] || fail "campaign merge job $id ended $state"
[ "$(ls "$out"/journal.shard-*-of-3.txt | wc -l)" -eq 3 ] || fail "not 3 shard journals"
[ "$(grep -l '^set-up ran$' "$out"/slurm/*.out | wc -l)" -eq 4 ] || fail "the set-up line did not run in every job"
grep -q "merged from the shards' journals" "$out/report.md" || fail "report.md not merged"
"${compare[@]}" campaign local_campaign "$out" || fail "the Slurm campaign differs"

echo "check_slurm: bench (4 points, 3 tasks, and a resubmission) and campaign (6 cases, 3 tasks) through Slurm equal the local runs"
