#!/usr/bin/env bash
# A one-node Slurm cluster on this machine (Debian's slurmctld, slurmd and munge), as root and
# without systemd, to try the job-array launcher (deploy/slurm/submit.sh) for real.
#
#   deploy/slurm-local.sh start   install the packages where missing, write slurm.conf, start
#                                 munged, slurmctld and slurmd, wait until the node is idle
#   deploy/slurm-local.sh stop    stop the three daemons by the pids in their pid files
#
# State, logs and pid files go under $TIEDARCH_SLURM_STATE (default /tmp/tiedarch-slurm).
# /etc/slurm/slurm.conf is written only where it is missing or was written by this script.
set -euo pipefail

state="${TIEDARCH_SLURM_STATE:-/tmp/tiedarch-slurm}"
conf=/etc/slurm/slurm.conf
marker="# written by tiedarch deploy/slurm-local.sh"

stop() {
    for pidfile in "$state/slurmd.pid" "$state/slurmctld.pid" /run/munge/munged.pid; do
        if [ -s "$pidfile" ]; then
            pid=$(cat "$pidfile")
            kill "$pid" 2>/dev/null || true
            for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
            rm -f "$pidfile"
        fi
    done
}

start() {
    if [ "$(id -u)" != 0 ]; then
        echo "slurm-local.sh: run as root (the daemons run as root and munge)" >&2
        exit 2
    fi
    if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null ||
        ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
        export DEBIAN_FRONTEND=noninteractive
        apt-get -qq -o DPkg::Lock::Timeout=300 update
        apt-get -y -qq -o DPkg::Lock::Timeout=300 install --no-install-recommends \
            slurmd slurmctld slurm-client munge >/dev/null
    fi
    if [ -e "$conf" ] && ! grep -qxF "$marker" "$conf"; then
        echo "slurm-local.sh: $conf exists and is not ours; not touching it" >&2
        exit 2
    fi
    start_ns=$(date +%s%N)
    mkdir -p "$state/spool" "$state/ctld" /etc/slurm
    cpus=$(nproc)
    memory_mb=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)
    cat >"$conf" <<CONF
$marker
ClusterName=local
SlurmctldHost=localhost
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SlurmUser=root
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmdSpoolDir=$state/spool
StateSaveLocation=$state/ctld
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
NodeName=localhost CPUs=$cpus RealMemory=$memory_mb State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
    stop
    mkdir -p /run/munge
    chown munge:munge /run/munge
    su -s /bin/sh munge -c /usr/sbin/munged
    slurmctld
    slurmd
    for _ in $(seq 120); do
        if [ "$(sinfo -h -o %t 2>/dev/null)" = idle ]; then
            ms=$(( ($(date +%s%N) - start_ns) / 1000000 ))
            printf 'slurm-local.sh: node localhost idle (%s CPUs) after %d.%03d s\n' "$cpus" \
                $((ms / 1000)) $((ms % 1000))
            return 0
        fi
        sleep 0.5
    done
    echo "slurm-local.sh: the node did not become idle in 60 s; see $state/*.log" >&2
    sinfo >&2 || true
    exit 1
}

case "${1:-start}" in
    start) start ;;
    stop) stop ;;
    *) echo "usage: $0 start|stop" >&2; exit 2 ;;
esac
