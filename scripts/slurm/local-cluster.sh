#!/usr/bin/env bash
# A one-node Slurm cluster on this machine (Debian 12, as root), for trying scripts/slurm/ without a real
# cluster: Debian's slurm-wlm + munge, configured as in the project's reference notes (slurm.md).
#
#   scripts/slurm/local-cluster.sh start    # installs what is missing, writes the config, starts the daemons
#   scripts/slurm/local-cluster.sh status   # sinfo
#   scripts/slurm/local-cluster.sh stop     # scontrol shutdown, then munged
#
# It writes /etc/slurm/slurm.conf and /etc/slurm/cgroup.conf (refusing to replace ones it did not write).
set -euo pipefail
marker="# written by pi2grasp scripts/slurm/local-cluster.sh"
[ "$(id -u)" -eq 0 ] || { echo "local-cluster.sh: run as root" >&2; exit 1; }

start() {
  local need=()
  for pkg in slurm-wlm munge; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || need+=("$pkg")
  done
  if [ ${#need[@]} -gt 0 ]; then
    echo "local-cluster: installing ${need[*]}" >&2
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" >&2
  fi
  mkdir -p /run/munge && chown munge:munge /run/munge
  if ! pgrep -u munge -x munged >/dev/null; then
    runuser -u munge -- /usr/sbin/munged
  fi
  munge -n | unmunge >/dev/null || { echo "local-cluster: munge does not work" >&2; exit 1; }
  local node cpus mem
  node="$(hostname -s)"
  cpus="$(nproc)"
  mem=$(( $(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo) - 1024 ))
  for f in /etc/slurm/slurm.conf /etc/slurm/cgroup.conf; do
    if [ -f "$f" ] && ! grep -qF "$marker" "$f"; then
      echo "local-cluster: $f exists and was not written by this script; not replacing it" >&2
      exit 1
    fi
  done
  mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
  cat > /etc/slurm/slurm.conf <<CONF
$marker
ClusterName=local
SlurmctldHost=$node
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
NodeName=$node CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=main Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
  printf '%s\nCgroupPlugin=cgroup/v1\nCgroupAutomount=no\n' "$marker" > /etc/slurm/cgroup.conf
  pgrep -x slurmctld >/dev/null || slurmctld
  pgrep -x slurmd >/dev/null || slurmd
  for _ in $(seq 1 60); do
    if sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then
      sinfo
      return 0
    fi
    sleep 1
  done
  echo "local-cluster: the node did not become idle within 60 s (see /var/log/slurm/)" >&2
  exit 1
}

stop() {
  scontrol shutdown 2>/dev/null || true
  for _ in $(seq 1 20); do
    pgrep -x slurmctld >/dev/null || pgrep -x slurmd >/dev/null || break
    sleep 0.5
  done
  local pid
  pid="$(pgrep -u munge -x munged || true)"
  [ -z "$pid" ] || kill "$pid"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) sinfo ;;
  *) sed -n '2,9p' "$0" >&2; exit 2 ;;
esac
