#!/usr/bin/env bash
# Idempotent bring-up of a real single-node Slurm on this Debian 12 host (as root; no systemd needed), following
# docs/slurm.md: Debian's slurm-wlm (22.05) and munge, a munge key, /etc/slurm/slurm.conf with this host
# (`hostname -s`) and `nproc` CPUs, munged + slurmctld + slurmd, then waits until `sinfo` shows the node idle.
#
#   scripts/start-slurm.sh          # installs the packages with apt-get if missing; prints what it started
#   scripts/stop-slurm.sh           # stops (by pid) only the daemons this script started
#
# Daemons already running are left as they are (a second call changes nothing). The daemons this script started
# are listed in $STATE (one name per line) for stop-slurm.sh. Exit status 0 once the node is idle.
set -euo pipefail
STATE=${RESUSFOAM_SLURM_STATE:-/run/resusfoam-slurm}
mkdir -p "$STATE"
say() { echo "[start-slurm] $*" >&2; }

if [ "$(id -u)" != 0 ]; then
    say "must run as root (it installs packages and starts munged/slurmctld/slurmd)"; exit 1
fi

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null \
        || ! command -v sinfo >/dev/null; then
    say "installing slurm-wlm and munge (apt-get)"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >/dev/null
    apt-get install -y -qq slurm-wlm munge >/dev/null
fi

# a daemon runs: the pid in its pid file is alive and is that program
alive() {  # alive NAME PIDFILE
    local pid
    [ -s "$2" ] || return 1
    pid=$(cat "$2" 2>/dev/null) || return 1
    [ -n "$pid" ] && [ -r "/proc/$pid/comm" ] && [ "$(cat "/proc/$pid/comm")" = "$1" ]
}

# 1. munge
MUNGE_PID=/run/munge/munged.pid
mkdir -p /etc/munge /run/munge /var/lib/munge /var/log/munge
if [ ! -s /etc/munge/munge.key ]; then
    say "creating /etc/munge/munge.key"
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
fi
chown munge:munge /etc/munge/munge.key /run/munge /var/lib/munge /var/log/munge
chmod 400 /etc/munge/munge.key
if ! alive munged "$MUNGE_PID"; then
    su -s /bin/sh munge -c /usr/sbin/munged
    grep -qx munged "$STATE/started" 2>/dev/null || echo munged >> "$STATE/started"
    say "started munged"
fi
for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
munge -n | unmunge | grep -q 'STATUS: *Success' || { say "munge -n | unmunge fails"; exit 1; }

# 2. slurm.conf for this host
HOST=$(hostname -s)
NCPU=$(nproc)
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
CONF=$(cat <<EOF
# written by ResusFoam scripts/start-slurm.sh: single node $HOST, $NCPU CPUs
ClusterName=local
SlurmctldHost=$HOST
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/affinity
MpiDefault=none
SlurmUser=root
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
KillWait=10
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
NodeName=$HOST CPUs=$NCPU State=UNKNOWN
PartitionName=debug Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
)
changed=0
if [ ! -f /etc/slurm/slurm.conf ] || [ "$(cat /etc/slurm/slurm.conf)" != "$CONF" ]; then
    printf '%s\n' "$CONF" > /etc/slurm/slurm.conf
    changed=1
    say "wrote /etc/slurm/slurm.conf ($HOST, $NCPU CPUs)"
fi

# 3. daemons
# a changed slurm.conf (plugins) needs fresh daemons: stop the running ones by their pid files first
stop_daemon() {  # stop_daemon NAME PIDFILE
    local pid
    pid=$(cat "$2")
    kill "$pid"
    for _ in $(seq 100); do [ -d "/proc/$pid" ] || return 0; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
}
for d in slurmd slurmctld; do
    if [ "$changed" = 1 ] && alive $d /run/$d.pid; then
        say "slurm.conf changed: restarting $d"
        stop_daemon $d /run/$d.pid
    fi
done
if ! alive slurmctld /run/slurmctld.pid; then
    /usr/sbin/slurmctld
    grep -qx slurmctld "$STATE/started" 2>/dev/null || echo slurmctld >> "$STATE/started"
    say "started slurmctld"
fi
if ! alive slurmd /run/slurmd.pid; then
    /usr/sbin/slurmd
    grep -qx slurmd "$STATE/started" 2>/dev/null || echo slurmd >> "$STATE/started"
    say "started slurmd"
fi

for i in $(seq 120); do
    st=$(sinfo -h -n "$HOST" -o '%T' 2>/dev/null | head -1 || true)
    case "$st" in
        idle|mixed|allocated|completing) say "node $HOST $st"; exit 0 ;;
        down*|drain*|drained*)
            [ "$i" -lt 10 ] || scontrol update NodeName="$HOST" State=RESUME 2>/dev/null || true ;;
    esac
    sleep 0.5
done
say "the node did not become idle within 60 s (sinfo: ${st:-no answer}); see /var/log/slurm/*.log"
exit 1
