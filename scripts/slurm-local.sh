#!/usr/bin/env bash
# A private single-node Slurm cluster on this machine, for the tests (label `slurm`) and for
# trying `mightysim slurm` without a real cluster:
#
#   scripts/slurm-local.sh start     # munged, slurmctld and slurmd; waits until the node is idle
#   export SLURM_CONF=$MIGHTYSIM_SLURM_DIR/slurm.conf   (start prints the line to use)
#   scripts/slurm-local.sh status    # exit 0 running, 3 not running
#   scripts/slurm-local.sh stop      # cancels its jobs, ends exactly the daemons it started
#
# Everything (munge key and socket, slurm.conf, state, spool, logs, pid files) lives in one
# folder: $MIGHTYSIM_SLURM_DIR, by default ${TMPDIR:-/tmp}/mightysim-slurm.<uid>. No systemd, no
# slurmdbd, nothing under /etc. The daemons run as the calling user (root in CI).
#
# Settings (environment): MIGHTYSIM_SLURM_DIR (the folder), MIGHTYSIM_SLURM_PORT (the first
# port tried for slurmctld; slurmd takes the next free one; default 6817),
# MIGHTYSIM_SLURM_WAIT (seconds to wait for the node to be idle or the jobs to end; default 60).
# Needs the Debian packages slurm-wlm and munge (scripts/install-deps.sh installs them).
set -euo pipefail

dir=${MIGHTYSIM_SLURM_DIR:-${TMPDIR:-/tmp}/mightysim-slurm.$(id -u)}
wait_seconds=${MIGHTYSIM_SLURM_WAIT:-60}
conf=$dir/slurm.conf
socket=$dir/munge/munge.socket
export SLURM_CONF=$conf

say() { echo "slurm-local: $*" >&2; }

# The daemons this script starts, each with the pid file it writes and a word of its command
# line (so that a pid reused by another process is never signalled).
daemons=(slurmd slurmctld munged)
pid_file() { echo "$dir/run/$1.pid"; }

# The pid in $1's pid file when that process is alive and is $1 started with our folder.
running_pid() {
  local file pid cmdline
  file=$(pid_file "$1")
  [[ -f $file ]] || return 1
  pid=$(<"$file")
  [[ $pid =~ ^[0-9]+$ ]] || return 1
  [[ -r /proc/$pid/cmdline ]] || return 1
  cmdline=$(tr '\0' ' ' 2>/dev/null <"/proc/$pid/cmdline") || return 1
  [[ $cmdline == *"$1"* && $cmdline == *"$dir"* ]] || return 1
  echo "$pid"
}

print_logs() {
  local log
  for log in "$dir"/log/*.log; do
    [[ -f $log ]] || continue
    echo "---- $log (last 40 lines)" >&2
    tail -n 40 "$log" >&2
  done
}

# Free when nothing accepts a connection on it (bash's /dev/tcp: no extra package needed).
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }

free_port_from() {
  local port=$1
  while ! port_free "$port"; do
    port=$((port + 1))
    ((port < 65000)) || { say "no free TCP port from $1"; return 1; }
  done
  echo "$port"
}

# Waits (at most wait_seconds) until "$@" succeeds; 1 on timeout.
wait_until() {
  local deadline=$((SECONDS + wait_seconds))
  until "$@"; do
    ((SECONDS < deadline)) || return 1
    sleep 0.2
  done
}

node_idle() { [[ $(sinfo -h -N -o %t 2>/dev/null) == idle ]]; }
no_jobs() { [[ -z $(squeue -h -o %i 2>/dev/null) ]]; }
# slurmstepd keeps a socket in the spool folder per running step; gone when the job's
# processes are.
no_steps() { [[ -z $(find "$dir/spool" -type s 2>/dev/null) ]]; }
# Processes other than this script's with our folder in their command line: none once stopped.
leftovers() {
  local p cmdline
  for p in /proc/[0-9]*; do
    [[ ${p#/proc/} == "$$" || ${p#/proc/} == "$BASHPID" ]] && continue
    cmdline=$(tr '\0' ' ' 2>/dev/null <"$p/cmdline") || continue
    [[ $cmdline == *"$dir/"* ]] && echo "${p#/proc/} ($cmdline)"
  done
  return 0
}

write_conf() {
  local host cpus mem_mb ctld_port slurmd_port user
  host=$(hostname -s)
  cpus=$(nproc)
  # 90% of the memory, so slurmd never finds less than configured.
  mem_mb=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)
  ctld_port=$(free_port_from "${MIGHTYSIM_SLURM_PORT:-6817}")
  slurmd_port=$(free_port_from $((ctld_port + 1)))
  user=$(id -un)
  cat >"$conf" <<EOF
# Written by scripts/slurm-local.sh: a private single-node cluster in $dir.
ClusterName=mightysim-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$(pid_file slurmctld)
SlurmdPidFile=$(pid_file slurmd)
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# No cgroups: processes are tracked through /proc, tasks are not bound.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
SchedulerType=sched/builtin
# Schedule on every event at once (the default waits up to 3 s to batch them).
SchedulerParameters=batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
# Finished jobs stay visible to scontrol show job for an hour.
MinJobAge=3600
KillWait=30
SlurmdParameters=config_overrides
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
}

start() {
  local d missing=()
  for d in munged mungekey slurmctld slurmd sinfo squeue scancel; do
    command -v "$d" >/dev/null || missing+=("$d")
  done
  if ((${#missing[@]})); then
    say "not found: ${missing[*]}; install slurm-wlm and munge (scripts/install-deps.sh)"
    exit 2
  fi
  for d in "${daemons[@]}"; do
    if running_pid "$d" >/dev/null; then
      say "already running in $dir ($d pid $(running_pid "$d")); stop it first"
      exit 1
    fi
  done
  rm -rf "$dir/state" "$dir/spool" "$dir/log" "$dir/run" "$dir/munge"
  mkdir -p "$dir"/{state,spool,log,run,munge}
  chmod 711 "$dir" "$dir/munge"

  mungekey --create --keyfile="$dir/munge/munge.key"
  chmod 400 "$dir/munge/munge.key"
  munged --socket="$socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$(pid_file munged)" --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge/munged.seed" --force
  if ! wait_until running_pid munged >/dev/null; then
    say "munged did not start"
    print_logs
    stop
    exit 1
  fi
  # munged writes its pid file after it forked; the check above waited for it.
  if ! munge -n -S "$socket" | unmunge -S "$socket" >/dev/null; then
    say "munge credentials do not round-trip on $socket"
    print_logs
    stop
    exit 1
  fi

  write_conf
  slurmctld -f "$conf" -i
  slurmd -f "$conf"
  if ! wait_until node_idle; then
    say "the node is not idle after ${wait_seconds} s:"
    sinfo -N -l >&2 || true
    print_logs
    stop
    exit 1
  fi
  say "running in $dir: $(sinfo -h -o '%P %D node(s) %c CPUs %t')"
  echo "export SLURM_CONF=$conf"
}

# SIGTERM to each daemon named that is running, then waits for them (SIGKILL after
# wait_seconds, and status 1).
end_daemons() {
  local d pid pids=() status=0
  for d in "$@"; do
    pid=$(running_pid "$d") || continue
    kill -TERM "$pid" 2>/dev/null || true
    pids+=("$d:$pid")
  done
  local deadline=$((SECONDS + wait_seconds))
  for d in "${pids[@]}"; do
    pid=${d#*:}
    while kill -0 "$pid" 2>/dev/null && ((SECONDS < deadline)); do sleep 0.1; done
    if kill -0 "$pid" 2>/dev/null; then
      say "${d%%:*} (pid $pid) did not end on SIGTERM; sending SIGKILL"
      kill -KILL "$pid" 2>/dev/null || true
      status=1
    fi
    rm -f "$(pid_file "${d%%:*}")"
  done
  return $status
}

stop() {
  local status=0
  if running_pid slurmctld >/dev/null; then
    # Jobs first, so that no job step outlives the daemons.
    scancel --quiet --full --user="$(id -un)" 2>/dev/null || true
    if ! wait_until no_jobs; then
      say "jobs still listed after ${wait_seconds} s:"
      squeue >&2 || true
      status=1
    fi
  fi
  if ! wait_until no_steps; then
    say "job steps still running after ${wait_seconds} s: $(find "$dir/spool" -type s)"
    status=1
  fi
  # slurmd and slurmctld together (each takes a second or two to shut down), then munged.
  end_daemons slurmd slurmctld || status=1
  end_daemons munged || status=1
  local left
  left=$(leftovers)
  if [[ -n $left ]]; then
    say "still running: $left"
    status=1
  fi
  return $status
}

status() {
  local d pid up=0
  for d in "${daemons[@]}"; do
    if pid=$(running_pid "$d"); then
      echo "$d: running (pid $pid)"
      up=$((up + 1))
    else
      echo "$d: not running"
    fi
  done
  if ((up == ${#daemons[@]})); then
    sinfo -N -o '%N %P %c %t' || true
    return 0
  fi
  return 3
}

case ${1:-} in
  start) start ;;
  stop)
    if stop; then say "stopped ($dir)"; else
      print_logs
      exit 1
    fi
    ;;
  status) status ;;
  *)
    echo "usage: $0 start|stop|status   (folder: \$MIGHTYSIM_SLURM_DIR, now $dir)" >&2
    exit 2
    ;;
esac
