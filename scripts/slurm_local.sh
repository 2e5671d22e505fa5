#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for the tests and for trying `--slurm` (docs/slurm.md):
#
#   bash scripts/slurm_local.sh start [DIR]    install slurm-wlm and munge if missing (apt-get,
#                                               as root), start munged, slurmctld and slurmd
#                                               with their state in DIR, wait until the node is idle
#   bash scripts/slurm_local.sh stop [DIR]     stop the daemons this script started in DIR
#   bash scripts/slurm_local.sh status [DIR]   say whether they run, and show the node
#   bash scripts/slurm_local.sh env [DIR]      print the line that points Slurm's commands at it
#
# DIR defaults to $E2COOP_SLURM_DIR or /tmp/e2coop-slurm. Apart from installing the packages, nothing
# outside DIR is written: the daemons use DIR/slurm.conf (commands find it through SLURM_CONF), a
# munge key and socket of their own, and run as the calling user. No systemd is needed: the daemons are started by hand.
# Accounting is off (no slurmdbd), so `sacct` shows nothing: use squeue, scontrol or sbatch --wait.
# The ports are E2COOP_SLURM_PORT (slurmctld, default 6817) and the one after it (slurmd).
set -euo pipefail

action=${1:-}
dir=${2:-${E2COOP_SLURM_DIR:-/tmp/e2coop-slurm}}
port=${E2COOP_SLURM_PORT:-6817}

usage() {
  echo "usage: bash scripts/slurm_local.sh start|stop|status|env [DIR]" >&2
  exit 2
}

say() { echo "slurm_local: $*" >&2; }

install_missing() {
  local missing=()
  command -v slurmctld >/dev/null 2>&1 || missing+=(slurmctld)
  command -v slurmd >/dev/null 2>&1 || missing+=(slurmd)
  command -v sbatch >/dev/null 2>&1 || missing+=(slurm-client)
  command -v munged >/dev/null 2>&1 || missing+=(munge)
  command -v mungekey >/dev/null 2>&1 || missing+=(munge)
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    say "missing ${missing[*]}: install them (apt-get install slurm-wlm munge) or run this as root"
    exit 1
  fi
  say "installing slurm-wlm and munge with apt-get"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
    slurmctld slurmd slurm-client munge >/dev/null \
    || { apt-get update -q >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -q \
           --no-install-recommends slurmctld slurmd slurm-client munge >/dev/null; }
}

alive() {  # PIDFILE: the process it names runs
  [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null
}

write_config() {
  local user host cpus
  user=$(id -un)
  host=$(hostname -s)
  cpus=$(nproc)
  mkdir -p "$dir/munge" "$dir/slurmctld" "$dir/slurmd" "$dir/log"
  chmod 700 "$dir/munge"
  cat >"$dir/slurm.conf" <<CONFIG_END
# Written by scripts/slurm_local.sh: a single-node cluster for tests ($dir).
ClusterName=e2coop-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/slurmctld
SlurmdSpoolDir=$dir/slurmd/%n
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
InactiveLimit=0
KillWait=10
MinJobAge=600
SlurmctldTimeout=60
SlurmdTimeout=60
# Start pending jobs (a merge whose tasks are done) within a second or two, not the default minute.
SchedulerParameters=sched_interval=1,bf_interval=1
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONFIG_END
}

start() {
  install_missing
  mkdir -p "$dir"
  if alive "$dir/slurmctld.pid" || alive "$dir/slurmd.pid"; then
    say "already running in $dir (stop it first: bash scripts/slurm_local.sh stop $dir)"
    exit 1
  fi
  write_config
  export SLURM_CONF=$dir/slurm.conf
  if ! alive "$dir/munge/munged.pid"; then
    [ -s "$dir/munge/munge.key" ] || mungekey --create --keyfile="$dir/munge/munge.key" >/dev/null
    chmod 600 "$dir/munge/munge.key"
    munged --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
      --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" \
      --seed-file="$dir/munge/munged.seed" --force
  fi
  slurmctld -f "$SLURM_CONF"
  slurmd -f "$SLURM_CONF"
  local waited=0
  until sinfo -h -N -o '%t' 2>/dev/null | grep -q '^idle'; do
    if [ $waited -ge 60 ]; then
      say "the node did not become idle in 60 s; logs in $dir/log:"
      tail -n 5 "$dir/log/"*.log >&2 || true
      stop
      exit 1
    fi
    sleep 1
    waited=$((waited + 1))
  done
  say "running in $dir ($(nproc) CPUs, partition 'local'); for Slurm's commands:"
  echo "export SLURM_CONF=$SLURM_CONF"
}

stop_daemon() {  # NAME PIDFILE
  alive "$2" || return 0
  local pid
  pid=$(cat "$2")
  kill "$pid" 2>/dev/null || true
  for _ in $(seq 50); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.2
  done
  say "$1 ($pid) did not stop in 10 s: killed"
  kill -9 "$pid" 2>/dev/null || true
}

stop() {
  stop_daemon slurmd "$dir/slurmd.pid"
  stop_daemon slurmctld "$dir/slurmctld.pid"
  stop_daemon munged "$dir/munge/munged.pid"
  rm -f "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"
  say "stopped the daemons of $dir"
}

status() {
  local all=0
  for d in slurmctld:"$dir/slurmctld.pid" slurmd:"$dir/slurmd.pid" munged:"$dir/munge/munged.pid"; do
    if alive "${d#*:}"; then echo "${d%%:*} running ($(cat "${d#*:}"))"; else echo "${d%%:*} not running"; all=1; fi
  done
  [ $all -eq 0 ] && SLURM_CONF=$dir/slurm.conf sinfo -N
  return $all
}

case "$action" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  env) echo "export SLURM_CONF=$dir/slurm.conf" ;;
  *) usage ;;
esac
