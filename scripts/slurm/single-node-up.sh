#!/usr/bin/env bash
# Brings up a one-node Slurm cluster on this machine (slurmctld and slurmd
# on localhost, munge authentication), for trying mii-sweep-array.sh
# without a cluster, and for the Slurm test (tests/slurm_array.rs).
#
# Usage (as root): bash scripts/slurm/single-node-up.sh [--install]
#   --install   apt-get install slurm-wlm and munge when they are missing
#               (Debian/Ubuntu; CI does this in .ci/run).
#
# Idempotent: when the cluster already answers (`scontrol ping`), it only
# waits for the node to be idle. Configuration written: /etc/slurm/slurm.conf
# (only when it does not exist, or was written by this script) and the munge
# key (when missing). Daemons run as root with ProctrackType=proctrack/linuxproc
# and TaskPlugin=task/none, so no cgroups or systemd are needed (containers).
# Logs: /var/log/slurm/slurmctld.log and slurmd.log.
set -euo pipefail

install=0
[[ "${1:-}" == "--install" ]] && install=1

die() { echo "single-node-up: $*" >&2; exit 1; }

[[ $(id -u) -eq 0 ]] || die "run as root (it starts munged, slurmctld and slurmd)"

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  if [[ $install -eq 1 ]]; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
  else
    die "slurm-wlm and munge are not installed: apt-get install slurm-wlm munge (or run with --install)"
  fi
fi

wait_idle() {
  for _ in $(seq 1 60); do
    state=$(sinfo -h -n localhost -o %T 2>/dev/null | head -1 || true)
    case "$state" in
      idle|mixed|allocated|completing) echo "single-node-up: node localhost is $state"; return 0 ;;
      down*|drain*|fail*) scontrol update nodename=localhost state=resume >/dev/null 2>&1 || true ;;
    esac
    sleep 1
  done
  die "node localhost not idle after 60 s (state: ${state:-none}); see /var/log/slurm/slurmd.log and slurmctld.log"
}

if scontrol ping 2>/dev/null | grep -q UP; then
  wait_idle
  exit 0
fi

# munge: a key, its folders, the daemon (as the munge user).
if [[ ! -s /etc/munge/munge.key ]]; then
  mkdir -p /etc/munge
  dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
fi
mkdir -p /run/munge /var/lib/munge /var/log/munge
chown munge:munge /etc/munge /etc/munge/munge.key /run/munge /var/lib/munge /var/log/munge
chmod 0700 /etc/munge /var/lib/munge /var/log/munge
chmod 0400 /etc/munge/munge.key
chmod 0755 /run/munge
if ! pgrep -u munge -x munged >/dev/null; then
  runuser -u munge -- /usr/sbin/munged
fi
for _ in $(seq 1 20); do munge -n >/dev/null 2>&1 && break; sleep 0.5; done
munge -n | unmunge >/dev/null || die "munge does not work (see /var/log/munge/munged.log)"

# slurm.conf for one node of this machine's cores.
conf=/etc/slurm/slurm.conf
marker="# written by mii scripts/slurm/single-node-up.sh"
if [[ -e $conf ]] && ! grep -qF "$marker" "$conf"; then
  die "$conf exists and was not written by this script: not touching it"
fi
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
cpus=$(nproc)
mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))
cat > "$conf" <<CONF
$marker
ClusterName=mii-local
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
NodeName=localhost CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=local Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF

pgrep -x slurmctld >/dev/null || slurmctld
for _ in $(seq 1 30); do scontrol ping 2>/dev/null | grep -q UP && break; sleep 1; done
scontrol ping | grep -q UP || die "slurmctld did not start (see /var/log/slurm/slurmctld.log)"
pgrep -x slurmd >/dev/null || slurmd -N localhost
wait_idle
