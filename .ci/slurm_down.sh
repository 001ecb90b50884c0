#!/usr/bin/env bash
# Stop the Slurm started by .ci/slurm_up.sh: cancel its jobs, stop the daemons it started by
# PID in reverse start order, put back a previous /etc/slurm/slurm.conf, remove its state.
set -uo pipefail

STATE=${FOWTWIN_SLURM_STATE:-/tmp/fowtwin-slurm}
CONF=/etc/slurm/slurm.conf
[[ -f $STATE/pids ]] || exit 0  # nothing of ours is running

scancel --full --user "$(id -u)" >/dev/null 2>&1 || true
tac "$STATE/pids" | while read -r pid; do
    kill -TERM "$pid" 2>/dev/null || continue
    for _ in $(seq 40); do
        kill -0 "$pid" 2>/dev/null || break
        sleep 0.5
    done
    kill -KILL "$pid" 2>/dev/null || true
done
if [[ -e $CONF.fowtwin-saved ]]; then
    mv -f "$CONF.fowtwin-saved" "$CONF"
else
    rm -f "$CONF"
fi
rm -rf "$STATE"
echo "slurm_down: stopped"
