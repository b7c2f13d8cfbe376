#!/usr/bin/env bash
# A one-machine Slurm cluster (munge, slurmctld, slurmd from Debian's slurm-wlm) for the cluster
# tests and for trying `study run --executor slurm` without a cluster. Everything it writes is
# under STATE_DIR (default /tmp/slamtune-slurm); the daemons listen on this machine only.
#   scripts/slurm-single-node.sh up [STATE_DIR]     start (idempotent); prints the config path
#   scripts/slurm-single-node.sh down [STATE_DIR]   stop the daemons
# The settings suit a container: processes tracked by their parent pid (proctrack/linuxproc),
# no task binding (task/none), cgroup plugin v1 with nothing constrained, no accounting
# database (sacct then has nothing to say; slamtune watches squeue).
# Needs root (slurmd starts jobs as their submitting user). Users of the cluster export
# SLURM_CONF=STATE_DIR/slurm.conf, which slamtune's tests do.
set -euo pipefail

action=${1:-}
state=${2:-/tmp/slamtune-slurm}
[ "$action" = up ] || [ "$action" = down ] || {
  echo "usage: $0 up|down [STATE_DIR]" >&2
  exit 2
}
if [ "$(id -u)" -ne 0 ]; then
  echo "slurm-single-node: run as root (slurmd starts jobs as their users)" >&2
  exit 1
fi
for program in munged slurmctld slurmd; do
  command -v "$program" >/dev/null || [ -x "/usr/sbin/$program" ] || {
    echo "slurm-single-node: $program is missing (install slurm-wlm and munge:" \
      "scripts/install-deps.sh does)" >&2
    exit 1
  }
done

conf=$state/slurm.conf
stop_daemon() {
  local pidfile=$1
  if [ -f "$pidfile" ]; then
    local pid
    pid=$(cat "$pidfile")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
    rm -f "$pidfile"
  fi
}

if [ "$action" = down ]; then
  stop_daemon "$state/slurmd.pid"
  stop_daemon "$state/slurmctld.pid"
  stop_daemon "$state/munge/munged.pid"
  exit 0
fi

host=$(hostname -s)
cpus=$(nproc)
memory_mb=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 512))
mkdir -p "$state"/{spool,ctld,log,munge}
chmod 755 "$state"

# munge: a key of this cluster's own, a socket in the state folder.
if [ ! -f "$state/munge/munge.key" ]; then
  dd if=/dev/urandom of="$state/munge/munge.key" bs=1024 count=1 status=none
fi
chown -R munge:munge "$state/munge"
chmod 700 "$state/munge"
chmod 400 "$state/munge/munge.key"
socket=$state/munge/munge.socket
if ! { [ -f "$state/munge/munged.pid" ] && kill -0 "$(cat "$state/munge/munged.pid")" 2>/dev/null; }; then
  runuser -u munge -- /usr/sbin/munged --key-file="$state/munge/munge.key" \
    --socket="$socket" --pid-file="$state/munge/munged.pid" \
    --log-file="$state/munge/munged.log" --seed-file="$state/munge/munged.seed" --force
fi

cat >"$conf" <<EOF
ClusterName=slamtune
SlurmctldHost=$host
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
SchedulerType=sched/backfill
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
MinJobAge=30
NodeName=$host CPUs=$cpus RealMemory=$memory_mb State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
cat >"$state/cgroup.conf" <<'EOF'
CgroupPlugin=cgroup/v1
ConstrainCores=no
ConstrainRAMSpace=no
ConstrainDevices=no
EOF

export SLURM_CONF=$conf
if ! { [ -f "$state/slurmctld.pid" ] && kill -0 "$(cat "$state/slurmctld.pid")" 2>/dev/null; }; then
  /usr/sbin/slurmctld -f "$conf" -i
fi
if ! { [ -f "$state/slurmd.pid" ] && kill -0 "$(cat "$state/slurmd.pid")" 2>/dev/null; }; then
  /usr/sbin/slurmd -f "$conf"
fi

# Ready when the node takes jobs.
for _ in $(seq 100); do
  node_state=$(sinfo -h -n "$host" -o %T 2>/dev/null || true)
  case "$node_state" in
    idle* | mixed* | allocated*) echo "$conf"; exit 0 ;;
    down* | drain*) scontrol update NodeName="$host" State=RESUME >/dev/null 2>&1 || true ;;
  esac
  sleep 0.2
done
echo "slurm-single-node: the node did not become idle (state '${node_state:-none}'); see" \
  "$state/log/slurmctld.log and $state/log/slurmd.log:" >&2
tail -5 "$state/log/slurmd.log" >&2 || true
exit 1
