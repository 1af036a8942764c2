#!/usr/bin/env bash
# Stops, by the pids in their pid files, the daemons that scripts/start-slurm.sh started (slurmd, slurmctld, then
# munged); daemons it found already running are left alone. Idempotent.
set -euo pipefail
STATE=${RESUSFOAM_SLURM_STATE:-/run/resusfoam-slurm}
[ -f "$STATE/started" ] || exit 0
stop() {  # stop NAME PIDFILE
    grep -qx "$1" "$STATE/started" || return 0
    local pid
    pid=$(cat "$2" 2>/dev/null || true)
    if [ -n "$pid" ] && [ -r "/proc/$pid/comm" ] && [ "$(cat "/proc/$pid/comm")" = "$1" ]; then
        kill "$pid"
        for _ in $(seq 100); do [ -d "/proc/$pid" ] || break; sleep 0.1; done
        [ ! -d "/proc/$pid" ] || kill -9 "$pid" 2>/dev/null || true
        echo "[stop-slurm] stopped $1 (pid $pid)" >&2
    fi
}
stop slurmd /run/slurmd.pid
stop slurmctld /run/slurmctld.pid
stop munged /run/munge/munged.pid
rm -f "$STATE/started"
