#!/usr/bin/env bash
# A one-node Slurm cluster for the study tests, in a temporary folder, with
# no systemd, cgroups or slurmdbd (Debian's slurm-wlm and munge; the
# configuration measured in the project's Slurm notes):
#
#   .ci/slurm.sh start   # prints `export SLURM_CONF=…; export FABER_SLURM_DIR=…`
#   .ci/slurm.sh stop DIR
#
# `start` makes DIR, a munge key and a slurm.conf for this machine
# (NodeName node1 at 127.0.0.1, so the hostname does not matter), starts
# munged, slurmctld and slurmd by hand and waits until the node is idle.
# `stop` empties the queue, stops the three daemons by their pids and
# removes DIR. Runs as root (SlurmUser=root), as CI does.
set -euo pipefail

start() {
    local D cpus
    D=$(mktemp -d /tmp/faber-slurm.XXXXXX)
    cpus=$(nproc)
    mkdir -p "$D"/{etc,munge,run,log,state,spool,out}
    chmod 755 "$D" "$D/run"
    chmod 700 "$D/munge"
    mungekey --create --keyfile="$D/munge/munge.key"
    munged --foreground --key-file="$D/munge/munge.key" --socket="$D/run/munge.socket.2" \
        --pid-file="$D/run/munged.pid" --seed-file="$D/munge/munged.seed" \
        --log-file="$D/log/munged.log" >"$D/log/munged.out" 2>&1 &
    echo $! >"$D/run/munged.bgpid"
    local n=0
    until munge -n -S "$D/run/munge.socket.2" 2>/dev/null | unmunge -S "$D/run/munge.socket.2" >/dev/null 2>&1; do
        sleep 0.05; n=$((n + 1))
        if [ "$n" -gt 200 ]; then echo "slurm.sh: munged did not start" >&2; cat "$D/log/munged.out" >&2; exit 1; fi
    done
    cat >"$D/etc/slurm.conf" <<EOF
ClusterName=faber
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$D/run/munge.socket.2,cred_expire=10
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/run/slurmctld.pid
SlurmdPidFile=$D/run/slurmd.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerParameters=sched_interval=2,bf_interval=2
ReturnToService=2
MpiDefault=none
MailProg=/bin/true
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$D/log/jobcomp.log
NodeName=node1 NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
    export SLURM_CONF="$D/etc/slurm.conf"
    slurmctld -D -f "$SLURM_CONF" >"$D/log/slurmctld.out" 2>&1 &
    echo $! >"$D/run/slurmctld.bgpid"
    slurmd -D -N node1 -f "$SLURM_CONF" >"$D/log/slurmd.out" 2>&1 &
    echo $! >"$D/run/slurmd.bgpid"
    n=0
    until [ "$(sinfo -h -o %T 2>/dev/null)" = idle ]; do
        sleep 0.1; n=$((n + 1))
        if [ "$n" -gt 300 ]; then
            echo "slurm.sh: the node did not become idle in 30 s" >&2
            tail -5 "$D/log/slurmctld.log" "$D/log/slurmd.log" >&2 || true
            stop "$D"; exit 1
        fi
    done
    echo "export SLURM_CONF=$SLURM_CONF; export FABER_SLURM_DIR=$D"
}

stop() {
    local D=$1 p d
    [ -d "$D" ] || return 0
    export SLURM_CONF="$D/etc/slurm.conf"
    scancel --user="$(id -un)" 2>/dev/null || true
    local n=0
    while squeue -h -o %i 2>/dev/null | grep -q .; do
        sleep 0.1; n=$((n + 1)); [ "$n" -gt 100 ] && break
    done
    for d in slurmd slurmctld munged; do
        [ -f "$D/run/$d.bgpid" ] || continue
        p=$(cat "$D/run/$d.bgpid")
        kill -TERM "$p" 2>/dev/null || continue
        n=0
        while kill -0 "$p" 2>/dev/null; do
            sleep 0.05; n=$((n + 1))
            if [ "$n" -gt 100 ]; then kill -KILL "$p" 2>/dev/null || true; fi
        done
    done
    # A step daemon left by a job that did not end in time.
    pkill -KILL -x slurmstepd 2>/dev/null || true
    rm -rf "$D"
}

case "${1:-}" in
    start) start ;;
    stop) stop "${2:?usage: slurm.sh stop DIR}" ;;
    *) echo "usage: slurm.sh start | stop DIR" >&2; exit 2 ;;
esac
