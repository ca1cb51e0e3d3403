#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for testing the scale-out scripts: munged,
# slurmctld and slurmd, their config, state and logs in one folder.
#   scripts/slurm/local_cluster.sh start DIR   # prints the export line for SLURM_CONF
#   scripts/slurm/local_cluster.sh stop DIR
# Needs root and Debian's slurm-wlm and munge packages. The node is this host, with the CPUs
# and memory that `slurmd -C` reports. Nothing outside DIR is changed except /run/munge (munged's
# socket, and its pid, log and seed files, there because munged runs as the munge user, who may
# not reach DIR: mktemp -d makes folders only their owner can enter).
set -euo pipefail
action=${1:-}
dir=${2:-}
if [ -z "$action" ] || [ -z "$dir" ]; then
  echo "usage: local_cluster.sh start|stop DIR" >&2
  exit 2
fi

stop() {
  for daemon in slurmd slurmctld; do
    if [ -f "$dir/$daemon.pid" ]; then
      pid=$(cat "$dir/$daemon.pid")
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      rm -f "$dir/$daemon.pid"
    fi
  done
  if [ -f "$dir/munged.pid" ]; then
    kill "$(cat "$dir/munged.pid")" 2>/dev/null || true
    rm -f "$dir/munged.pid" /run/munge/hvio-munged.pid /run/munge/hvio-munged.seed
    if [ -f /run/munge/hvio-munged.log ]; then mv /run/munge/hvio-munged.log "$dir/munged.log"; fi
  fi
}

case "$action" in
  start)
    mkdir -p "$dir/state" "$dir/spool"
    dir=$(cd "$dir" && pwd)
    node=$(slurmd -C | head -n 1)
    host=$(hostname -s)
    cat > "$dir/slurm.conf" <<CONF
ClusterName=hvio-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
    # Debian's munge package makes /etc/munge/munge.key; munged runs as its own user. A munged
    # that already answers (a system service) is used as it is.
    if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
      [ -f /etc/munge/munge.key ] || mungekey --create
      mkdir -p /run/munge
      chown munge:munge /run/munge
      runuser -u munge -- munged --pid-file=/run/munge/hvio-munged.pid \
        --log-file=/run/munge/hvio-munged.log --seed-file=/run/munge/hvio-munged.seed
      cp /run/munge/hvio-munged.pid "$dir/munged.pid"
    fi
    slurmctld -f "$dir/slurm.conf"
    slurmd -f "$dir/slurm.conf"
    export SLURM_CONF="$dir/slurm.conf"
    for _ in $(seq 100); do
      if sinfo -h -o %T 2>/dev/null | grep -qx idle; then
        echo "export SLURM_CONF=$dir/slurm.conf"
        exit 0
      fi
      sleep 0.2
    done
    echo "local_cluster.sh: the node did not become idle; logs in $dir" >&2
    stop
    exit 1
    ;;
  stop) stop ;;
  *)
    echo "local_cluster.sh: unknown action '$action' (start|stop)" >&2
    exit 2
    ;;
esac
