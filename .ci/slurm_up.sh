#!/usr/bin/env bash
# Start a single-node Slurm (Debian's munge/slurmctld/slurmd) for tests/workflow/test_slurm.py.
#
# Installs the packages with apt if needed, writes /etc/slurm/slurm.conf (state, spool and logs
# in $FOWTWIN_SLURM_STATE, default /tmp/fowtwin-slurm; free ports on 127.0.0.1; a previous file
# is kept as slurm.conf.fowtwin-saved and put back by .ci/slurm_down.sh), starts munged,
# slurmctld and slurmd in the background (their PIDs in $STATE/pids), waits until the node is
# idle and a `sbatch --wait` job ran. Stop it with `bash .ci/slurm_down.sh`.
# Exit status 0 = Slurm is up; otherwise the reason is printed and the Slurm test will skip.
# Traps this set-up avoids: a private SLURM_CONF does not work (the executor plugin deletes
# every SLURM_* variable inside a job, so `srun` there reads the default path); without an
# accounting database `sacct` never answers, so the test runs the plugin with
# `--slurm-status-command squeue`, which needs MinJobAge >= 3 x its init seconds; RealMemory
# must be set (the default of 1 MB rejects any --mem); the host is not called localhost, so
# slurmd starts with `-N localhost`. Slurm 22.05 (Debian 12) as root, no systemd, no cgroups.
set -euo pipefail

STATE=${FOWTWIN_SLURM_STATE:-/tmp/fowtwin-slurm}
CONF=/etc/slurm/slurm.conf
PACKAGES=(munge slurmctld slurmd slurm-client)

if [[ $(id -u) -ne 0 ]]; then
    echo "slurm_up: starting a Slurm cluster needs root" >&2
    exit 1
fi
if sinfo -h >/dev/null 2>&1; then
    echo "slurm_up: a Slurm cluster already answers here ($CONF); using it as it is"
    exit 0
fi

# --- install ---------------------------------------------------------------------------------
if ! command -v munged >/dev/null || ! command -v slurmctld >/dev/null \
    || ! command -v slurmd >/dev/null || ! command -v sbatch >/dev/null; then
    export DEBIAN_FRONTEND=noninteractive
    install=(apt-get install -y -q --no-install-recommends "${PACKAGES[@]}")
    if ! "${install[@]}" >/dev/null; then  # stale package lists: update once and retry
        apt-get update -q >/dev/null || true
        "${install[@]}" >/dev/null || {
            echo "slurm_up: cannot install ${PACKAGES[*]} with apt-get" >&2
            exit 1
        }
    fi
fi

# --- configure -------------------------------------------------------------------------------
rm -rf "$STATE"
mkdir -p "$STATE/ctld" "$STATE/slurmd"
free_port() {
    python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
mkdir -p "$(dirname "$CONF")"
if [[ -e $CONF ]]; then
    cp -p "$CONF" "$CONF.fowtwin-saved"
fi
cpus=$(nproc)
mem_mb=$(($(getconf PAGE_SIZE) * $(getconf _PHYS_PAGES) / 1048576 * 9 / 20))
cat >"$CONF" <<EOF
# written by fowtwin .ci/slurm_up.sh (temporary single-node cluster; .ci/slurm_down.sh restores)
ClusterName=fowtwinci
SlurmctldHost=localhost
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SlurmdParameters=config_overrides
ReturnToService=2
MinJobAge=600
MailProg=/bin/true
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/slurmd
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/slurmctld.log
SlurmdLogFile=$STATE/slurmd.log
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF

# --- start (PIDs recorded one per line, in start order) --------------------------------------
wait_for() {  # seconds, description, command...
    local end=$((SECONDS + $1)) what=$2
    shift 2
    until "$@" >/dev/null 2>&1; do
        if ((SECONDS >= end)); then
            echo "slurm_up: timed out waiting for $what" >&2
            tail -n 20 "$STATE"/*.out "$STATE"/*.log 2>/dev/null >&2 || true
            exit 1
        fi
        sleep 0.5
    done
}
: >"$STATE/pids"
if ! munge -n >/dev/null 2>&1; then
    mkdir -p /run/munge
    chown munge:munge /run/munge
    setpriv --reuid=munge --regid=munge --init-groups munged --foreground \
        >"$STATE/munged.out" 2>&1 &
    echo $! >>"$STATE/pids"
    wait_for 20 munged munge -n
fi
slurmctld -D -i >"$STATE/slurmctld.out" 2>&1 &
echo $! >>"$STATE/pids"
slurmd -D -N localhost >"$STATE/slurmd.out" 2>&1 &
echo $! >>"$STATE/pids"
idle() { [[ $(sinfo -h -o %T 2>/dev/null) == idle ]]; }
wait_for 60 "the Slurm node to be idle" idle
sbatch --wait -o "$STATE/smoke.log" --wrap "echo ok" >/dev/null
if [[ $(cat "$STATE/smoke.log") != ok ]]; then
    echo "slurm_up: the smoke job did not print ok" >&2
    exit 1
fi
echo "slurm_up: Slurm is up (node idle, smoke job ran); state in $STATE"
