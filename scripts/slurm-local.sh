#!/usr/bin/env bash
# scripts/slurm-local.sh — install (if needed) and (re)start a one-node Slurm
# cluster "rotorbear" on this machine, without systemd.
#
#   sudo bash scripts/slurm-local.sh      # idempotent: safe to run again
#
# What it does:
#   1. apt-installs slurm-wlm + munge if they are missing (non-interactive,
#      package maintainer scripts are kept from starting daemons);
#   2. creates a munge key on first run, (re)starts munged as user munge and
#      checks `munge -n | unmunge`;
#   3. writes /etc/slurm/slurm.conf (one node = this host, partition "debug",
#      no accounting, no cgroups);
#   4. stops any running slurmctld/slurmd (scontrol shutdown, then their pid
#      files), starts both again, resumes the node if it is DOWN/DRAINED and
#      waits (bounded) until the node is idle.
#
# Exit codes: 0 ok (node idle, or mixed/allocated if jobs survived a restart)
#             1 unexpected error
#             2 Slurm cannot be set up on this machine: not root, no apt-get,
#               or the packages cannot be installed (the honest "skip" case)
#             3 munge is installed but munged / `munge -n | unmunge` fails
#             4 slurmctld/slurmd cannot be started or the node never becomes
#               idle within SLURM_LOCAL_TIMEOUT (logs are printed)
#
# Environment knobs (all optional):
#   SLURM_LOCAL_TIMEOUT=60     seconds to wait for the node to become idle
#   SLURM_LOCAL_NEW_KEY=1      force a new munge key even if one exists
set -euo pipefail

log() { printf '[slurm-local] %s\n' "$*" >&2; }
die() { local rc=$1; shift; log "ERROR: $*"; exit "$rc"; }

[ "$(id -u)" -eq 0 ] || die 2 "must run as root (installs packages, starts daemons)"
command -v apt-get >/dev/null || command -v slurmctld >/dev/null || die 2 "no apt-get and no Slurm installed"

T_START=$(date +%s)
TIMEOUT=${SLURM_LOCAL_TIMEOUT:-60}

CLUSTER=rotorbear
NODE=$(hostname -s 2>/dev/null || uname -n)
NODE=${NODE%%.*}
CONF_DIR=/etc/slurm
CONF=$CONF_DIR/slurm.conf
LOG_DIR=/var/log/slurm
STATE_DIR=/var/lib/slurm/slurmctld
SPOOL_DIR=/var/lib/slurm/slurmd
CTLD_PID=/run/slurmctld.pid
SLURMD_PID=/run/slurmd.pid
MUNGE_KEY=/etc/munge/munge.key
MUNGE_PID=/run/munge/munged.pid
MUNGE_MARK=/etc/munge/.slurm-local-key

# ---------------------------------------------------------------- helpers ---

# pid_of_daemon PIDFILE COMM -> prints the pid if the file names a live
# process whose command name is COMM (guards against stale/reused pids).
pid_of_daemon() {
  local pidfile=$1 comm=$2 pid
  [ -r "$pidfile" ] || return 1
  pid=$(tr -dc '0-9' <"$pidfile" 2>/dev/null || true)
  [ -n "$pid" ] || return 1
  [ -r "/proc/$pid/comm" ] || return 1
  [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$comm" ] || return 1
  printf '%s\n' "$pid"
}

# stop_daemon PIDFILE COMM: TERM, wait up to 15 s, then KILL. Only touches the
# process named by our own pid file.
stop_daemon() {
  local pidfile=$1 comm=$2 pid i
  if pid=$(pid_of_daemon "$pidfile" "$comm"); then
    log "stopping $comm (pid $pid)"
    kill -TERM "$pid" 2>/dev/null || true
    for i in $(seq 1 30); do
      [ -d "/proc/$pid" ] || break
      sleep 0.5
    done
    if [ -d "/proc/$pid" ]; then
      log "$comm (pid $pid) ignored SIGTERM, sending SIGKILL"
      kill -KILL "$pid" 2>/dev/null || true
      sleep 0.5
    fi
  fi
  rm -f "$pidfile"
}

show_logs() {
  local f
  for f in "$LOG_DIR/slurmctld.log" "$LOG_DIR/slurmd.log" /var/log/munge/munged.log; do
    if [ -r "$f" ]; then
      printf '===== tail -n 40 %s =====\n' "$f" >&2
      tail -n 40 "$f" >&2 || true
    fi
  done
}

# ---------------------------------------------------------- 1. packages ---

pkg_installed() {
  dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q 'install ok installed'
}

T_INSTALL0=$(date +%s)
PKGS=(slurm-wlm slurmctld slurmd slurm-client munge)
missing=()
for p in "${PKGS[@]}"; do pkg_installed "$p" || missing+=("$p"); done
if [ "${#missing[@]}" -gt 0 ]; then
  log "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  # Keep the packages' maintainer scripts from starting daemons themselves
  # (we start them below with our own config). Only if no policy exists yet.
  policy_added=0
  if [ ! -e /usr/sbin/policy-rc.d ]; then
    printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d
    chmod 0755 /usr/sbin/policy-rc.d
    policy_added=1
    trap '[ "$policy_added" = 1 ] && rm -f /usr/sbin/policy-rc.d' EXIT
  fi
  apt_install() {
    apt-get install -y -q --no-install-recommends \
      -o Dpkg::Options::=--force-confdef -o Dpkg::Options::=--force-confold \
      "${missing[@]}"
  }
  if ! apt_install; then
    log "apt-get install failed; running apt-get update and retrying"
    apt-get update -q || die 2 "apt-get update failed (no package mirror reachable?)"
    apt_install || die 2 "cannot install ${missing[*]}"
  fi
  if [ "$policy_added" = 1 ]; then rm -f /usr/sbin/policy-rc.d; policy_added=0; fi
fi
for p in "${PKGS[@]}"; do pkg_installed "$p" || die 2 "package $p is not installed"; done
for b in munged munge unmunge slurmctld slurmd sinfo scontrol sbatch; do
  command -v "$b" >/dev/null || die 2 "$b not found after install"
done
T_INSTALL=$(( $(date +%s) - T_INSTALL0 ))

SLURM_VERSION=$(slurmd -V 2>/dev/null | awk '{print $2}')
log "Slurm version: ${SLURM_VERSION:-unknown}"

# ------------------------------------------------------------- 2. munge ---

T_START0=$(date +%s)
id munge >/dev/null 2>&1 || die 3 "user munge does not exist (munge package broken?)"
install -d -o munge -g munge -m 0700 /etc/munge /var/lib/munge /var/log/munge
install -d -o munge -g munge -m 0755 /run/munge

new_key=0
if [ ! -s "$MUNGE_KEY" ] || [ ! -e "$MUNGE_MARK" ] || [ "${SLURM_LOCAL_NEW_KEY:-0}" = 1 ]; then
  new_key=1
  log "creating a fresh munge key"
  rm -f "$MUNGE_KEY"
  if command -v mungekey >/dev/null; then
    mungekey --create --keyfile="$MUNGE_KEY" --force
  else
    dd if=/dev/urandom of="$MUNGE_KEY" bs=1024 count=1 status=none
  fi
  : >"$MUNGE_MARK"
fi
chown munge:munge "$MUNGE_KEY"
chmod 0400 "$MUNGE_KEY"

stop_daemon "$MUNGE_PID" munged
if ! runuser -u munge -- /usr/sbin/munged 2>/tmp/slurm-local-munged.err; then
  log "munged refused to start ($(tr '\n' ' ' </tmp/slurm-local-munged.err)); retrying with --force"
  runuser -u munge -- /usr/sbin/munged --force \
    || { cat /tmp/slurm-local-munged.err >&2; show_logs; die 3 "cannot start munged"; }
fi
ok=0
for i in $(seq 1 20); do
  if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then ok=1; break; fi
  sleep 0.5
done
[ "$ok" = 1 ] || { munge -n | unmunge || true; show_logs; die 3 "munge -n | unmunge fails"; }
log "munged up (munge -n | unmunge ok)"

# ------------------------------------------------------- 3. slurm.conf ---

CPUS=$(nproc)
MEM_MB=$(awk '/^MemTotal:/ {print int($2/1024)}' /proc/meminfo)
# Stay clearly below what slurmd detects, else the node is drained as
# "Low RealMemory": 90 % of MemTotal, and at least 1 MiB less than it.
REAL_MEM=$(( MEM_MB * 9 / 10 ))
[ "$REAL_MEM" -ge 1 ] || REAL_MEM=1

install -d -m 0755 "$CONF_DIR" "$LOG_DIR" /var/lib/slurm "$STATE_DIR" "$SPOOL_DIR"

TMP_CONF=$(mktemp "$CONF_DIR/.slurm.conf.XXXXXX")
cat >"$TMP_CONF" <<EOF
# Written by scripts/slurm-local.sh — one-node cluster on this host.
# Regenerated on every run; edit the script, not this file.
ClusterName=$CLUSTER
SlurmctldHost=$NODE(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=6817
SlurmdPort=6818
AuthType=auth/munge
StateSaveLocation=$STATE_DIR
SlurmdSpoolDir=$SPOOL_DIR
SlurmctldPidFile=$CTLD_PID
SlurmdPidFile=$SLURMD_PID
SlurmctldLogFile=$LOG_DIR/slurmctld.log
SlurmdLogFile=$LOG_DIR/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# No cgroups anywhere.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SwitchType=switch/none
MpiDefault=none
# No mail program is installed; avoids "Configured MailProg is invalid".
MailProg=/bin/true
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
# No accounting: sacct does not work; use squeue / scontrol show job.
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
# Keep finished jobs visible to 'scontrol show job' for 10 minutes.
MinJobAge=600
# A job whose dependency can never be met (e.g. afterok on a failed job) is
# cancelled instead of pending forever with DependencyNeverSatisfied.
DependencyParameters=kill_invalid_depend
SlurmctldTimeout=60
SlurmdTimeout=120
InactiveLimit=0
KillWait=10
Waittime=0
NodeName=$NODE NodeAddr=127.0.0.1 NodeHostname=$NODE CPUs=$CPUS RealMemory=$REAL_MEM State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
chmod 0644 "$TMP_CONF"
mv -f "$TMP_CONF" "$CONF"
log "wrote $CONF (node $NODE, CPUs=$CPUS, RealMemory=$REAL_MEM)"

# -------------------------------------------------- 4. (re)start Slurm ---

# Clean shutdown of whatever runs now: ask slurmctld (it also stops slurmd),
# then make sure via our pid files.
if pid_of_daemon "$CTLD_PID" slurmctld >/dev/null; then
  log "slurmctld running: scontrol shutdown"
  timeout 10 scontrol shutdown >/dev/null 2>&1 || true
  for i in $(seq 1 20); do
    pid_of_daemon "$CTLD_PID" slurmctld >/dev/null || break
    sleep 0.5
  done
fi
stop_daemon "$SLURMD_PID" slurmd
stop_daemon "$CTLD_PID" slurmctld

start_ctld() {
  # slurmctld daemonizes itself; "$@" may add -c (clear state).
  slurmctld "$@" || return 1
  local i
  for i in $(seq 1 40); do
    if timeout 5 scontrol ping 2>/dev/null | grep -q 'UP'; then return 0; fi
    pid_of_daemon "$CTLD_PID" slurmctld >/dev/null || { sleep 0.5; pid_of_daemon "$CTLD_PID" slurmctld >/dev/null || return 1; }
    sleep 0.5
  done
  return 1
}
log "starting slurmctld"
if ! start_ctld; then
  log "slurmctld did not come up with saved state; retrying with a cold start (-c)"
  stop_daemon "$CTLD_PID" slurmctld
  start_ctld -c || { show_logs; die 4 "cannot start slurmctld"; }
fi

log "starting slurmd"
slurmd -N "$NODE" || { show_logs; die 4 "cannot start slurmd"; }

# Wait until the node is usable; resume it if it is left DOWN/DRAINED from a
# previous run (e.g. after slurmd was killed).
state=""
deadline=$(( $(date +%s) + TIMEOUT ))
last_resume=0
while :; do
  state=$(sinfo -h -N -n "$NODE" -o %T 2>/dev/null | head -n1 || true)
  case "$state" in
    idle|mixed|allocated|completing) break ;;
    down*|drain*|fail*|inval*)
      now=$(date +%s)
      if pid_of_daemon "$SLURMD_PID" slurmd >/dev/null && [ $(( now - last_resume )) -ge 3 ]; then
        log "node $NODE is '$state': scontrol update state=resume"
        scontrol update nodename="$NODE" state=resume >/dev/null 2>&1 || true
        last_resume=$now
      fi ;;
  esac
  if ! pid_of_daemon "$SLURMD_PID" slurmd >/dev/null && [ "$(date +%s)" -gt $(( deadline - TIMEOUT + 5 )) ]; then
    show_logs; die 4 "slurmd exited (node state '${state:-?}')"
  fi
  if [ "$(date +%s)" -ge "$deadline" ]; then
    scontrol show node "$NODE" >&2 || true
    show_logs
    die 4 "node $NODE not idle after ${TIMEOUT}s (state '${state:-?}')"
  fi
  sleep 1
done
T_STARTUP=$(( $(date +%s) - T_START0 ))

printf 'slurm-local: OK Slurm %s cluster=%s node=%s state=%s cpus=%s realmem=%sMB partition=debug key=%s install=%ss startup=%ss total=%ss\n' \
  "${SLURM_VERSION:-?}" "$CLUSTER" "$NODE" "$state" "$CPUS" "$REAL_MEM" \
  "$([ "$new_key" = 1 ] && echo new || echo kept)" "$T_INSTALL" "$T_STARTUP" "$(( $(date +%s) - T_START ))"
