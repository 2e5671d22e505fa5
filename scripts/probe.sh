#!/usr/bin/env bash
# A scan of the command's behaviour under hostile probes (issue 15, "Done when"): bad input must
# end with exit 2 (3 for a plugin module that does not load) and one short `e2coop:` line, output
# failures with exit 1 and one line, no output directory may be left with a half-written file,
# and inputs that used to blow up must stay within modest time and memory.
#
#   bash scripts/probe.sh [E2COOP_BINARY]      (default: build/bin/e2coop of this repository)
#
# One line per probe: its name, the command's exit status and the verdict (ok, or FAIL and why),
# then a summary; E2COOP_PROBE_VERBOSE=1 also shows the first lines of each probe's stderr. Exit
# status 0 when every probe passed, 1 otherwise. Everything the probes create is in one fresh
# temporary directory, removed at the end (tmpfs mounts unmounted). Needs bash, coreutils, perl;
# GNU time (peak RSS), root (tmpfs mounts) and a C compiler (plugin probes) are optional.
# shellcheck disable=SC2317  # the check functions are called through `probe --check`
set -u

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BIN=${1:-$ROOT/build/bin/e2coop}
[[ $BIN == /* ]] || BIN=$PWD/$BIN
if [[ ! -x $BIN ]]; then
  echo "probe.sh: $BIN: no such executable (build first, or pass the binary)" >&2
  exit 1
fi

FRONT=benchmarks/scenarios/obstacle_in_front.yaml   # relative: every probe runs in $ROOT
CONFIG=$ROOT/benchmarks/planners.yaml
TIMEOUT=60          # seconds per probe command; a hang is a reported failure
MAX_MESSAGE=400     # characters of the one `e2coop:` line
MAX_STDERR=4096     # bytes of stderr for a refused input (a message that echoes megabytes fails)

WORK=$(mktemp -d "${TMPDIR:-/tmp}/e2coop_probe.XXXXXX") || exit 1
MOUNTS=()
BACKGROUND=()
cleanup() {
  local pid m f
  for f in "$WORK"/*.pid; do  # the process groups of probe commands still running
    [[ -f $f ]] && kill -TERM -- "-$(cat "$f")" 2>/dev/null
  done
  for pid in "${BACKGROUND[@]}"; do kill "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; done
  for m in "${MOUNTS[@]}"; do umount "$m" 2>/dev/null || umount -l "$m" 2>/dev/null; done
  rm -rf "$WORK"
}
trap cleanup EXIT
trap 'exit 130' INT TERM HUP

TIME=/usr/bin/time
if ! [[ -x $TIME ]] || ! "$TIME" -f %M -o /dev/null true 2>/dev/null; then
  TIME=""
  echo "note: GNU time (/usr/bin/time, Debian package 'time') is missing: peak RSS is not checked"
fi

PASSED=0
FAILED=0
SEQ=0

report() {  # NAME STATUS VERDICT
  printf '%-40s exit %-5s %s\n' "$1" "$2" "$3"
  if [[ $3 == ok* ]]; then PASSED=$((PASSED + 1)); else FAILED=$((FAILED + 1)); fi
}

# run_cmd TAG TIMEOUT STDOUT CMD...: runs CMD in $ROOT under timeout (and GNU time), stdin from
# /dev/null, stdout to STDOUT (default $WORK/TAG.out), stderr to $WORK/TAG.err; leaves the exit
# status in $WORK/TAG.rc, the peak RSS in KB in $WORK/TAG.rss and the elapsed seconds in
# $WORK/TAG.time.
run_cmd() {
  local tag=$1 limit=$2 out=${3:-$WORK/$1.out}
  shift 3
  local start end rc pid
  start=$(date +%s%N)
  # The address-space cap is a guard: an input that makes the program grow without bound ends as a
  # reported failure instead of starving the machine. timeout runs in a process group of its own
  # (the subshell's pid, as it is exec'd): the pid file lets the trap end that group.
  if [[ -n $TIME ]]; then
    (cd "$ROOT" && ulimit -v 4194304 && exec timeout -k 5 "$limit" "$TIME" -f %M -o "$WORK/$tag.rss" "$@") \
      >"$out" 2>"$WORK/$tag.err" </dev/null &
  else
    (cd "$ROOT" && ulimit -v 4194304 && exec timeout -k 5 "$limit" "$@") >"$out" 2>"$WORK/$tag.err" </dev/null &
  fi
  pid=$!
  echo "$pid" >"$WORK/$tag.pid"
  wait "$pid"
  rc=$?
  rm -f "$WORK/$tag.pid"
  end=$(date +%s%N)
  echo "$rc" >"$WORK/$tag.rc"
  awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f\n", (b - a) / 1e9 }' >"$WORK/$tag.time"
}

# show_stderr TAG: with E2COOP_PROBE_VERBOSE set, the first lines of the probe's stderr.
show_stderr() {
  [[ -n ${E2COOP_PROBE_VERBOSE:-} && -s $WORK/$1.err ]] || return 0
  head -n 3 "$WORK/$1.err" | LC_ALL=C tr -c '[:print:]\n' '?' | cut -c1-200 | sed 's/^/      stderr: /'
}

# check_message ERRFILE: the reasons why stderr is not one short `e2coop:` line (none: fine).
check_message() {
  local err=$1 n line size
  n=$(grep -c '^e2coop:' "$err")
  size=$(stat -c %s "$err")
  if [[ $n -ne 1 ]]; then
    printf '%s `e2coop:` lines on stderr (expected 1; stderr starts: %s); ' "$n" \
      "$(head -c 120 "$err" | tr -c '[:print:]' '?')"
    return
  fi
  line=$(grep -m1 '^e2coop:' "$err")
  if [[ ${#line} -gt $MAX_MESSAGE ]]; then printf 'message is %s characters; ' "${#line}"; fi
  if printf '%s' "$line" | LC_ALL=C grep -q '[[:cntrl:]]'; then
    printf 'message holds control characters; '
  fi
  if [[ $size -gt $MAX_STDERR ]]; then printf 'stderr is %s bytes; ' "$size"; fi
  if tr -d '\n' <"$err" | LC_ALL=C grep -q '[[:cntrl:]]'; then
    printf 'stderr holds control characters; '
  fi
}

# check_out DIR IS_RUN: the reasons why DIR holds a half-written output (none: fine).
check_out() {
  local dir=$1 is_run=$2 temps have=0 f
  [[ -d $dir ]] || return 0
  temps=$(find "$dir" \( -name '*.tmp.*' -o -name '*.tmp' \) -printf '%P ' 2>/dev/null)
  [[ -z $temps ]] || printf 'temporaries left in --out: %s; ' "${temps:0:200}"
  if [[ $is_run == 1 ]]; then
    for f in metrics.json trajectory.csv obstacles.csv; do [[ -e $dir/$f ]] && have=$((have + 1)); done
    if [[ $have -ne 0 && $have -ne 3 ]]; then
      printf 'only %s of metrics.json, trajectory.csv, obstacles.csv in --out (%s); ' "$have" \
        "$(find "$dir" -mindepth 1 -maxdepth 1 -printf '%f ')"
    fi
  fi
}

# check_only_lock DIR: the reasons why DIR holds anything but its .lock.
check_only_lock() {
  local left
  [[ -d $1 ]] || return 0
  left=$(find "$1" -mindepth 1 -maxdepth 1 ! -name .lock ! -name lost+found -printf '%f ')
  [[ -z $left ]] || printf 'left in %s: %s; ' "$(basename "$1")" "${left:0:200}"
}

# probe NAME CLASS [OPTIONS] -- CMD...
#   CLASS: bad-input (exit 2 and one short `e2coop:` line), output-failure (exit 1 and one line),
#          ok (exit 0), resource (exit --status, default 0, within --max-rss/--max-time; a
#          one-line message when the status is not 0).
#   --status N       the expected exit status (bad-input: 2, or 3 for a module that does not load)
#   --msg TEXT       the `e2coop:` line must contain TEXT (e.g. the key or the limit it names)
#   --stdout PATH    stdout goes there (e.g. /dev/full) instead of a file of the probe's
#   --timeout S      the command's time limit (default $TIMEOUT)
#   --max-rss MB     peak RSS limit;  --max-time S: elapsed time limit (both are then reported)
#   --only-lock DIR  nothing but .lock may be left in DIR
#   --check FUNC     FUNC prints further reasons of failure (it sees $P_OUT, $P_ERR, $P_RC)
# A `--out DIR` among the command's arguments is checked afterwards for temporaries and, for
# `run`, for an incomplete set of flight files.
probe() {
  local name=$1 class=$2
  shift 2
  local status="" msg="" stdout="" limit=$TIMEOUT max_rss="" max_time="" only_lock="" check=""
  while [[ $# -gt 0 && $1 != -- ]]; do
    case $1 in
      --status) status=$2; shift 2 ;;
      --msg) msg=$2; shift 2 ;;
      --stdout) stdout=$2; shift 2 ;;
      --timeout) limit=$2; shift 2 ;;
      --max-rss) max_rss=$2; shift 2 ;;
      --max-time) max_time=$2; shift 2 ;;
      --only-lock) only_lock=$2; shift 2 ;;
      --check) check=$2; shift 2 ;;
      *) echo "probe.sh: probe $name: unknown option $1" >&2; exit 1 ;;
    esac
  done
  shift
  case $class in
    bad-input) status=${status:-2} ;;
    output-failure) status=${status:-1} ;;
    ok) status=${status:-0} ;;
    resource) status=${status:-0} ;;
    *) echo "probe.sh: probe $name: unknown class $class" >&2; exit 1 ;;
  esac
  SEQ=$((SEQ + 1))
  local tag=p$SEQ
  run_cmd "$tag" "$limit" "$stdout" "$@"
  local rc rss="" elapsed reasons="" info="" i out_dir="" is_run=0
  rc=$(cat "$WORK/$tag.rc")
  elapsed=$(cat "$WORK/$tag.time")
  [[ -n $TIME && -s $WORK/$tag.rss ]] && rss=$(tail -n1 "$WORK/$tag.rss")
  [[ $rss =~ ^[0-9]+$ ]] || rss=""

  if [[ $rc -eq 124 ]]; then
    reasons+="did not finish within ${limit} s (a hang); "
  elif [[ $rc -eq 137 ]]; then
    reasons+="killed by SIGKILL (still running ${limit} s + 5 s later, or out of memory); "
  elif [[ $rc -ne $status ]]; then
    case $class in
      bad-input) reasons+="exit $rc for bad input (expected $status); " ;;
      output-failure) reasons+="exit $rc for an output failure (expected $status); " ;;
      *) reasons+="exit $rc (expected $status); " ;;
    esac
  fi
  if [[ $class == bad-input || $class == output-failure || ($class == resource && $status -ne 0) ]]; then
    reasons+=$(check_message "$WORK/$tag.err")
    if [[ -n $msg ]] && ! grep -m1 '^e2coop:' "$WORK/$tag.err" | grep -qF -- "$msg"; then
      reasons+="message does not name '$msg'; "
    fi
  fi
  if [[ -n $max_rss || -n $max_time ]]; then
    if [[ -n $rss ]]; then
      info+="rss $((rss / 1024)) MB, "
      [[ -n $max_rss && $((rss / 1024)) -gt $max_rss ]] && reasons+="peak RSS $((rss / 1024)) MB > $max_rss MB; "
    elif [[ -n $max_rss ]]; then
      info+="rss not measured (no GNU time), "
    fi
    info+="$elapsed s"
    if [[ -n $max_time ]] && awk -v e="$elapsed" -v m="$max_time" 'BEGIN { exit !(e > m) }'; then
      reasons+="took $elapsed s > $max_time s; "
    fi
  fi
  # The output directory of the command, if any, and whether it is `run`'s.
  local args=("$@")
  for ((i = 0; i < ${#args[@]}; i++)); do
    [[ ${args[i]} == "$BIN" && $((i + 1)) -lt ${#args[@]} && ${args[i + 1]} == run ]] && is_run=1
    [[ ${args[i]} == --out && $((i + 1)) -lt ${#args[@]} ]] && out_dir=${args[i + 1]}
  done
  if [[ -n $check ]]; then
    reasons+=$(P_OUT=${stdout:-$WORK/$tag.out} P_ERR=$WORK/$tag.err P_RC=$rc "$check")
  fi
  [[ -n $out_dir ]] && reasons+=$(check_out "$out_dir" "$is_run")
  [[ -n $only_lock ]] && reasons+=$(check_only_lock "$only_lock")

  local verdict
  if [[ -z $reasons ]]; then verdict="ok"; else verdict="FAIL: ${reasons%; }"; fi
  [[ -n $info ]] && verdict+=" ($info)"
  report "$name" "$rc" "$verdict"
  show_stderr "$tag"
}

# A tiny bench file (one point unless EXTRA sweeps, a 10 s time limit):
# bench_file PATH NAME SCENARIO PLANNER RUNS [EXTRA LINES].
bench_file() {
  printf 'name: %s\nscenario: %s\nconfig: %s\nplanners: [%s]\nruns: %s\nseed: 1\ntime_limit: 10\n%s' \
    "$2" "$3" "$CONFIG" "$4" "$5" "${6:-}" >"$1"
}

# Mounts a tmpfs of SIZE at DIR (created); fails (with nothing mounted) where mount is not allowed.
mount_tmpfs() {
  mkdir -p "$1"
  mount -t tmpfs -o "size=$2" tmpfs "$1" 2>/dev/null || return 1
  MOUNTS+=("$1")
}

echo "e2coop probe scan (issue 15): $BIN"
echo "scratch: $WORK"
SCAN_START=$(date +%s%N)

# --- baseline ------------------------------------------------------------------------------------
probe "run --out (baseline)" ok -- "$BIN" run "$FRONT" --planner FFPSO --out "$WORK/reference"
if [[ ! -f $WORK/reference/trajectory.csv ]]; then
  echo "note: the baseline flight wrote no trajectory.csv; the full-disk probes guess its size (64k)"
fi

# --- classic bad input ---------------------------------------------------------------------------
printf 'swarm: {count: 5\n' >"$WORK/syntax.yaml"
head -c 100000 /dev/zero | tr '\0' '[' >"$WORK/deep.yaml"
probe "unknown option" bad-input --msg --frobnicate -- "$BIN" run "$FRONT" --planner FFPSO --frobnicate
probe "unknown command" bad-input --msg fly -- "$BIN" fly
probe "missing scenario file" bad-input --msg "$WORK/nope.yaml" -- "$BIN" run "$WORK/nope.yaml" --planner FFPSO
probe "YAML syntax error" bad-input --msg "$WORK/syntax.yaml" -- "$BIN" run "$WORK/syntax.yaml" --planner FFPSO
probe "100000-deep nesting" bad-input --max-time 5 -- "$BIN" run "$WORK/deep.yaml" --planner FFPSO
probe "--set without =" bad-input --msg swarm.count -- "$BIN" run "$FRONT" --planner FFPSO --set swarm.count
probe "--seed -1" bad-input --msg --seed -- "$BIN" run "$FRONT" --planner FFPSO --seed -1
probe "--set swarm.speed=nan" bad-input --msg swarm.speed -- "$BIN" run "$FRONT" --planner FFPSO --set swarm.speed=nan
probe "--set max_time=inf" bad-input --msg max_time -- "$BIN" run "$FRONT" --planner FFPSO --set max_time=inf
probe "--time-limit -3" bad-input --msg --time-limit -- "$BIN" run "$FRONT" --planner FFPSO --time-limit -3
probe "unknown planner" bad-input --msg Nope -- "$BIN" run "$FRONT" --planner Nope
probe "missing bench file" bad-input --msg "$WORK/nope_bench.yaml" -- "$BIN" bench "$WORK/nope_bench.yaml" --out "$WORK/nope_bench_out"
# Control characters in the input are escaped in the message (item 4): an unknown key holding
# ESC [2J (clear screen) and a newline.
printf '? "bad\\e[2Jkey\\nsecond line"\n: 1\n' >"$WORK/control_key.yaml"
check_one_line() { [[ $(wc -l <"$P_ERR") -eq 1 ]] || printf 'stderr is %s lines, not one; ' "$(wc -l <"$P_ERR")"; }
probe "unknown key with ESC and newline" bad-input --check check_one_line -- \
  "$BIN" run "$WORK/control_key.yaml" --planner FFPSO
probe "--set key with ESC and newline" bad-input --check check_one_line -- \
  "$BIN" run "$FRONT" --planner FFPSO --set $'swarm.co\e[2Ju\nnt=5'

# --- issue 15 item 1: resume must not trust another experiment ------------------------------------
# An empty scenario file used to lose the identity lines of experiment.txt, so a rerun with another
# planner into the same --out was taken as a resume.
: >"$WORK/empty.yaml"
bench_file "$WORK/empty_ffpso.yaml" probe_empty "$WORK/empty.yaml" FFPSO 1
bench_file "$WORK/empty_ppso.yaml" probe_empty "$WORK/empty.yaml" PPSO 1
probe "item1: bench empty scenario" ok -- "$BIN" bench "$WORK/empty_ffpso.yaml" --out "$WORK/item1" --jobs 1
probe "item1: same --out, another planner" bad-input --msg "$WORK/item1" -- \
  "$BIN" bench "$WORK/empty_ppso.yaml" --out "$WORK/item1" --jobs 1
probe "item1: same bench again (a resume)" ok -- "$BIN" bench "$WORK/empty_ffpso.yaml" --out "$WORK/item1" --jobs 1

# --- issue 15 item 2: two benches into one --out at the same time --------------------------------
# Each used to delete the other's in-flight logs; the second must be refused (exit 2, a message),
# the first finish (exit 0), and no temporary may be left. The second starts once the first holds
# the directory (its logs/experiment.txt is written under the lock) and still has points to fly.
bench_file "$WORK/race.yaml" probe_race "$ROOT/$FRONT" FFPSO 2 \
  $'sweep:\n  obstacles[0].speed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n'
run_cmd race_a "$TIMEOUT" "" "$BIN" bench "$WORK/race.yaml" --out "$WORK/item2" --jobs 1 &
BACKGROUND+=($!)
for _ in $(seq 300); do [[ -f $WORK/item2/logs/experiment.txt ]] && break; sleep 0.1; done
run_cmd race_b "$TIMEOUT" "" "$BIN" bench "$WORK/race.yaml" --out "$WORK/item2" --jobs 1
wait "${BACKGROUND[@]}"
BACKGROUND=()
race_a=$(cat "$WORK/race_a.rc") race_b=$(cat "$WORK/race_b.rc")
reasons=""
if [[ $race_a -eq 0 && $race_b -eq 2 ]]; then
  reasons+=$(check_message "$WORK/race_b.err")
  grep -q 'another e2coop command is using this directory' "$WORK/race_b.err" ||
    reasons+="the refusal does not say the directory is in use; "
else
  reasons+="exits $race_a and $race_b (expected 0 for the first, 2 for the second; times $(cat "$WORK/race_a.time") s, $(cat "$WORK/race_b.time") s); "
fi
reasons+=$(check_out "$WORK/item2" 0)
[[ -f $WORK/item2/results.db ]] || reasons+="no results.db; "
report "item2: two benches into one --out" "$race_a/$race_b" "$([[ -z $reasons ]] && echo ok || echo "FAIL: ${reasons%; }")"
show_stderr race_a
show_stderr race_b

# --- issue 15 item 3: temporary names planted as symlinks ----------------------------------------
# The temporaries used to be path.tmp.PID, opened without O_EXCL/O_NOFOLLOW: a symlink planted there
# made the program overwrite its target. Plant links at every plausible name (the next few hundred
# PIDs, fixed names, mkstemp-looking names) pointing at a victim file, which must stay unchanged.
printf 'victim: must not change\n' >"$WORK/victim"
export VICTIM=$WORK/victim
cp "$WORK/victim" "$WORK/victim.orig"
plant() {  # DIR NAME...
  local dir=$1 base pid last s names=()
  shift
  mkdir -p "$dir"
  last=$(cat /proc/sys/kernel/ns_last_pid 2>/dev/null || echo $$)
  for base in "$@"; do
    for ((pid = last + 1; pid <= last + 300; pid++)); do names+=("$base.tmp.$pid"); done
    for s in tmp tmp.0 tmp.1 tmp.XXXXXX tmp.000000; do names+=("$base.$s" ".$base.$s"); done
  done
  (cd "$dir" && perl -e 'for (@ARGV) { symlink($ENV{VICTIM}, $_) or die "$_: $!\n" }' "${names[@]}") ||
    ln -sf "$WORK/victim" "$dir/${names[0]}"
}
# Checks the victim and then removes the planted links that are still there, so that only the
# program's own leftovers count as temporaries.
check_victim() {
  if ! cmp -s "$WORK/victim" "$WORK/victim.orig"; then
    printf 'the victim file was overwritten through a planted symlink; '
    cp "$WORK/victim.orig" "$WORK/victim"
  fi
  find "$WORK/item3" "$WORK/item3b" -type l -lname "$WORK/victim" -delete 2>/dev/null
}
plant "$WORK/item3" metrics.json trajectory.csv obstacles.csv
probe "item3: run with planted temp symlinks" ok --check check_victim -- \
  "$BIN" run "$FRONT" --planner FFPSO --out "$WORK/item3"
plant "$WORK/item3b" results.db summary.csv
plant "$WORK/item3b/logs" probe_plant_0000.log
bench_file "$WORK/plant.yaml" probe_plant "$ROOT/$FRONT" FFPSO 1
probe "item3: bench with planted temp symlinks" ok --check check_victim -- \
  "$BIN" bench "$WORK/plant.yaml" --out "$WORK/item3b" --jobs 1

# --- issue 15 item 4: input-driven blow-ups ------------------------------------------------------
# A 5 MB unknown key took 57 s and 858 MB and was echoed whole.
{ printf '? '; head -c 5242880 /dev/zero | tr '\0' k; printf '\n: 1\n'; } >"$WORK/huge_key.yaml"
probe "item4: 5 MB unknown key" bad-input --max-rss 200 --max-time 5 -- \
  "$BIN" run "$WORK/huge_key.yaml" --planner FFPSO --out "$WORK/item4_key"
rm -f "$WORK/huge_key.yaml"
# A 20 MB value took 2.1 GB.
{ printf 'name: '; head -c 20971520 /dev/zero | tr '\0' v; printf '\n'; } >"$WORK/huge_value.yaml"
probe "item4: 20 MB value" bad-input --max-rss 200 --max-time 5 -- \
  "$BIN" run "$WORK/huge_value.yaml" --planner FFPSO --out "$WORK/item4_value"
rm -f "$WORK/huge_value.yaml"
# /dev/zero grew until the kernel killed the process; a FIFO blocked for ever.
probe "item4: /dev/zero as the scenario" bad-input --timeout 20 --max-rss 200 --max-time 5 -- \
  "$BIN" run /dev/zero --planner FFPSO
mkfifo "$WORK/fifo.yaml"
probe "item4: a FIFO as the scenario" bad-input --timeout 10 --max-time 5 -- \
  "$BIN" run "$WORK/fifo.yaml" --planner FFPSO
# 3.7 M static obstacles ended in std::bad_alloc, exit 1; the cap (10000 in docs/scenario.md) is named.
awk 'BEGIN { print "swarm: {count: 2, radius: 5, destination: [100, 0]}"; print "static_obstacles:";
             for (i = 0; i < 20000; i++)
               printf "  - {type: sphere, center: [%d, %d], radius: 1}\n", 1000 + (i % 100) * 10, 1000 + int(i / 100) * 10 }' \
  >"$WORK/many_statics.yaml"
probe "item4: 20000 static obstacles" bad-input --msg 10000 --max-rss 200 --max-time 10 -- \
  "$BIN" run "$WORK/many_statics.yaml" --planner FFPSO
# Every trajectory sample of a long flight was kept in memory (675 MB after 20 s). Exit 1 for the
# time limit is expected; the samples stream to disk, and nothing but .lock may be left.
# (Kept in memory, the samples of these 5 s would be some 170 MB; streamed, about 15 MB.)
probe "item4: long 20-member flight" resource --status 1 --max-rss 100 --max-time 30 \
  --only-lock "$WORK/item4_long" -- \
  "$BIN" run "$FRONT" --planner FFPSO --set swarm.count=20 --set 'swarm.destination=[1000000,0]' \
  --set max_time=200000 --time-limit 5 --out "$WORK/item4_long"
# The --field-at grid grew with the scenario's extent: two members 100 km apart, one north of the
# other (a scene taller than wide), gave a 464 MB CSV.
printf 'name: far_apart\nmax_time: 4\nswarm: {formation: members, members: [[0, 0], [0, 100000]], destination: [400, 0]}\n' \
  >"$WORK/far_apart.yaml"
check_field_size() {
  local f big="" any=0
  for f in "$WORK"/item4_field/field_*.csv; do
    [[ -e $f ]] || continue
    any=1
    [[ $(stat -c %s "$f") -le 5242880 ]] || big+="$(basename "$f") $(($(stat -c %s "$f") / 1048576)) MB "
  done
  [[ $any -eq 1 || $P_RC -ne 0 ]] || printf 'no field_*.csv written; '
  [[ -z $big ]] || printf 'field files over 5 MB: %s; ' "$big"
}
probe "item4: --field-at, members 100 km apart" resource --max-rss 300 --max-time 20 \
  --check check_field_size -- \
  "$BIN" run "$WORK/far_apart.yaml" --planner FFPSO --field-at 1 --out "$WORK/item4_field"

# --- issue 15 item 5: bad values that failed late -------------------------------------------------
probe "item5: --set swarm.speed=1e308" bad-input --msg swarm.speed -- \
  "$BIN" run "$FRONT" --planner FFPSO --set swarm.speed=1e308
probe "item5: --set swarm.center=[-1e308,0]" bad-input --msg swarm.center -- \
  "$BIN" run "$FRONT" --planner FFPSO --set 'swarm.center=[-1e308, 0]'
printf 'swarm: {center: [-1e308, 0]}\n' >"$WORK/far_centre.yaml"
probe "item5: centre -1e308 in the file" bad-input --msg swarm.center -- \
  "$BIN" run "$WORK/far_centre.yaml" --planner FFPSO
probe "item5: --set obstacles[0].speed=1e308" bad-input --msg 'obstacles[0].speed' -- \
  "$BIN" run "$FRONT" --planner FFPSO --set 'obstacles[0].speed=1e308'
bench_file "$WORK/limit.yaml" probe_limit "$ROOT/$FRONT" FFPSO 1
sed -i 's/^time_limit: 10$/time_limit: 1e300/' "$WORK/limit.yaml"
probe "item5: bench time_limit 1e300" bad-input --msg time_limit -- \
  "$BIN" bench "$WORK/limit.yaml" --out "$WORK/item5_limit" --jobs 1
bench_file "$WORK/lambda.yaml" probe_lambda "$ROOT/$FRONT" E2Coop 1 $'set: {planner.lambda1: abc}\n'
probe "item5: bench set planner.lambda1: abc" bad-input --msg lambda1 -- \
  "$BIN" bench "$WORK/lambda.yaml" --out "$WORK/item5_lambda" --jobs 1
# Found by this scan: bench's --set planner.* values were not checked at all (a text or a
# misspelt name changed nothing, exit 0), and 1e9 for an integer parameter flew as 1.
bench_file "$WORK/plain.yaml" probe_plain "$ROOT/$FRONT" FFPSO 1
probe "item5: bench --set planner.lambda1=abc" bad-input --msg lambda1 -- \
  "$BIN" bench "$WORK/plain.yaml" --set planner.lambda1=abc --out "$WORK/item5_set_text" --jobs 1
probe "item5: bench --set planner.particles=1e9" bad-input --msg particles -- \
  "$BIN" bench "$WORK/plain.yaml" --set planner.particles=1e9 --out "$WORK/item5_set_int" --jobs 1
probe "item5: bench --set planner.particlez=30" bad-input --msg particlez -- \
  "$BIN" bench "$WORK/plain.yaml" --set planner.particlez=30 --out "$WORK/item5_set_name" --jobs 1
probe "item5: campaign --seed 2^64-1" bad-input --msg --seed --timeout 20 -- \
  "$BIN" campaign --seed 18446744073709551615 --count 2 --planners FFPSO --jobs 1 --out "$WORK/item5_seed"
probe "item5: campaign --count 99999999999" bad-input --msg --count --timeout 20 -- \
  "$BIN" campaign --count 99999999999 --planners FFPSO --jobs 1 --out "$WORK/item5_count"

# --- issue 15 item 6: output errors ---------------------------------------------------------------
# A full stdout exited 0.
probe "item6: run --json >/dev/full" output-failure --stdout /dev/full -- "$BIN" run "$FRONT" --planner FFPSO --json
probe "item6: run >/dev/full" output-failure --stdout /dev/full -- "$BIN" run "$FRONT" --planner FFPSO
probe "item6: planners >/dev/full" output-failure --stdout /dev/full -- "$BIN" planners
probe "item6: bench >/dev/full" output-failure --stdout /dev/full -- \
  "$BIN" bench "$WORK/plain.yaml" --out "$WORK/item6_bench_full" --jobs 1
# An --out that is a file, or that cannot be created, was reported as a planner failing in flight.
printf 'not a directory\n' >"$WORK/a_file"
check_file_kept() { [[ $(cat "$WORK/a_file") == "not a directory" ]] || printf 'the file given as --out changed; '; }
probe "item6: --out is a regular file" bad-input --msg "$WORK/a_file" --check check_file_kept -- \
  "$BIN" run "$FRONT" --planner FFPSO --out "$WORK/a_file"
probe "item6: --out /proc/e2coop_probe" bad-input --msg /proc/e2coop_probe -- \
  "$BIN" run "$FRONT" --planner FFPSO --out /proc/e2coop_probe
# A full disk left trajectory.csv behind although the message said nothing was written. A tmpfs
# of 16k (the trajectory does not fit), one that holds the trajectory but not the rest, and the
# latter with --field-at; a bench whose point log does not fit (8k), and one whose log fits but
# not results.db (32k).
fits=65536
if [[ -f $WORK/reference/trajectory.csv ]]; then
  fits=$(( ($(stat -c %s "$WORK/reference/trajectory.csv") + 4095) / 4096 * 4096 + 4096 ))
fi
full_disk() {  # NAME SIZE EXTRA-ARGS...
  local name=$1 size=$2 mnt=$WORK/tmpfs$SEQ
  shift 2
  if ! mount_tmpfs "$mnt" "$size"; then
    echo "note: $name: skipped, cannot mount a tmpfs here (not root, or no CAP_SYS_ADMIN)"
    return
  fi
  probe "$name" output-failure --only-lock "$mnt/out" -- \
    "$BIN" run "$FRONT" --planner FFPSO --out "$mnt/out" "$@"
}
full_disk "item6: run --out, full disk (16k)" 16k
full_disk "item6: run --out, disk full after traj." "$fits"
full_disk "item6: --field-at, disk full after traj." "$fits" --field-at 1
bench_file "$WORK/full.yaml" probe_full "$ROOT/$FRONT" FFPSO 1
for size in 8k 32k; do
  mnt=$WORK/tmpfs_bench_$size
  if mount_tmpfs "$mnt" "$size"; then
    probe "item6: bench --out, full disk ($size)" output-failure -- \
      "$BIN" bench "$WORK/full.yaml" --out "$mnt/out" --jobs 1
  else
    echo "note: item6: bench on a full disk ($size): skipped, cannot mount a tmpfs here"
  fi
done

# --- issue 15 item 7: plugins ---------------------------------------------------------------------
# A library without a manifest in a directory on E2COOP_PLUGIN_PATH used to be loaded by every
# command (its constructors ran). Its constructor creates a marker file: it must never appear.
CC_BIN=$(command -v cc || command -v gcc || command -v g++ || true)
mkdir -p "$WORK/plugins"
MARKER=$WORK/marker
check_marker() { [[ ! -e $MARKER ]] || { printf 'the foreign library was opened (its constructor ran); '; rm -f "$MARKER"; }; }
if [[ -n $CC_BIN ]]; then
  printf '#include <stdio.h>\n__attribute__((constructor)) static void probe_marker(void) {\n  FILE* f = fopen("%s", "w");\n  if (f) fclose(f);\n}\n' \
    "$MARKER" >"$WORK/marker.c"
  if "$CC_BIN" -x c -shared -fPIC -o "$WORK/plugins/libprobe_marker.so" "$WORK/marker.c" 2>"$WORK/cc.err"; then
    probe "item7: planners, foreign .so on path" ok --check check_marker -- \
      env E2COOP_PLUGIN_PATH="$WORK/plugins" "$BIN" planners
    probe "item7: run, foreign .so on path" ok --check check_marker -- \
      env E2COOP_PLUGIN_PATH="$WORK/plugins" "$BIN" run "$FRONT" --planner FFPSO
  else
    echo "note: item7: the foreign library did not compile ($(head -c 200 "$WORK/cc.err")): skipped"
  fi
else
  echo "note: item7: no C compiler: the foreign library probes are skipped"
fi
# A corrupt module with a manifest: only the commands that need its type fail, with exit 3 and the
# dynamic loader's own message (not "Bad file descriptor").
api=$(cat "$(dirname "$BIN")"/../lib/e2coop/plugins/*.e2coop-plugin "$(dirname "$BIN")"/../lib/*.e2coop-plugin \
        "$(dirname "$BIN")"/../plugins/*.e2coop-plugin "$(dirname "$BIN")"/../*/*.e2coop-plugin 2>/dev/null |
      sed -n 's/^api_version=//p' | head -n1)
api=${api:-3}
broken_module() {  # DIR
  mkdir -p "$1"
  head -c 4096 /dev/urandom >"$1/libprobe_broken.so"
  printf 'name=probe_broken\nlibrary=libprobe_broken.so\napi_version=%s\ntype=probe/Broken|a corrupt library\n' \
    "$api" >"$1/probe_broken.e2coop-plugin"
}
broken_module "$WORK/plugins"
printf 'planner_configs:\n  FFPSO: {type: baselines/FFPSO}\n  Broken: {type: probe/Broken}\n' >"$WORK/broken_planners.yaml"
check_not_broken() { ! grep -q probe_broken "$P_ERR" || printf 'stderr mentions the broken module; '; }
probe "item7: run another planner, corrupt .so" ok --check check_not_broken -- \
  env E2COOP_PLUGIN_PATH="$WORK/plugins" "$BIN" run "$FRONT" --planner FFPSO --config "$WORK/broken_planners.yaml"
check_loader_text() { ! grep -q 'Bad file descriptor' "$P_ERR" || printf 'says "Bad file descriptor", not the loader'"'"'s text; '; }
probe "item7: run the corrupt module's type" bad-input --status 3 --msg libprobe_broken.so --check check_loader_text -- \
  env E2COOP_PLUGIN_PATH="$WORK/plugins" "$BIN" run "$FRONT" --planner Broken --config "$WORK/broken_planners.yaml"
# `planners` lists every type's parameters, so it needs every module: exit 3 naming the broken one.
probe "item7: planners with a corrupt .so" bad-input --status 3 --msg libprobe_broken.so --check check_loader_text -- \
  env E2COOP_PLUGIN_PATH="$WORK/plugins" "$BIN" planners
# A world-writable directory (no sticky bit) on the path is refused with a warning: its broken
# module and foreign library are not used.
broken_module "$WORK/world"
[[ -f $WORK/plugins/libprobe_marker.so ]] && cp "$WORK/plugins/libprobe_marker.so" "$WORK/world/"
chmod 0777 "$WORK/world"
check_world_warning() {
  grep -q 'world-writable' "$P_ERR" || printf 'no warning about the world-writable directory; '
  ! grep -q 'probe/Broken' "$P_OUT" || printf 'the refused directory'"'"'s module is listed; '
  check_marker
}
probe "item7: world-writable plugin directory" ok --check check_world_warning -- \
  env E2COOP_PLUGIN_PATH="$WORK/world" "$BIN" planners

SCAN_END=$(date +%s%N)
echo
printf 'summary: %d probes, %d ok, %d FAIL (%s s)\n' "$((PASSED + FAILED))" "$PASSED" "$FAILED" \
  "$(awk -v a="$SCAN_START" -v b="$SCAN_END" 'BEGIN { printf "%.1f", (b - a) / 1e9 }')"
if [[ $FAILED -eq 0 ]]; then exit 0; else exit 1; fi
