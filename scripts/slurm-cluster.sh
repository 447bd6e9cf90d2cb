#!/usr/bin/env bash
# Brings up a one-node Slurm cluster on this machine, for the test suite's real Slurm test
# (tests/sweep_slurm.rs) and for trying `hexevo sweep run --executor slurm` without a cluster.
# This host is both the controller and the only compute node. Runs as root and needs no
# systemd or cgroups (CI machines and containers have neither), so daemons are started
# directly and processes are tracked with proctrack/linuxproc. No slurmdbd: no accounting.
#
#   scripts/slurm-cluster.sh          start (installs Debian/Ubuntu packages if missing)
#   scripts/slurm-cluster.sh stop     stop the daemons this script started
#
# Idempotent: when the cluster already answers and its node is usable, it does nothing.
# It writes /etc/slurm/slurm.conf only when that file is absent or was written by this
# script, so it never overwrites a real cluster's configuration.
set -euo pipefail

conf_dir=/etc/slurm
conf=$conf_dir/slurm.conf
marker="# Written by hexevo scripts/slurm-cluster.sh"
run_dir=/run/slurm
state_dir=/var/lib/slurm/slurmctld
spool_dir=/var/lib/slurm/slurmd
log_dir=/var/log/slurm
munge_run=/run/munge
munge_pid=$munge_run/munged.pid
ctld_pid=$run_dir/slurmctld.pid
slurmd_pid=$run_dir/slurmd.pid
node=$(hostname -s)

die() {
  echo "slurm-cluster.sh: $*" >&2
  exit 1
}

case ${1:-} in
"" | stop) ;;
*) die "unknown argument '$1' (expected nothing, to start, or 'stop')" ;;
esac
[[ $(id -u) -eq 0 ]] || die "must run as root (it installs packages and starts daemons)"

# Kills the process whose id a pid file holds, if it is alive, and waits for it to end.
stop_pidfile() {
  local file=$1 name=$2 pid
  [[ -s $file ]] || return 0
  pid=$(<"$file")
  if kill -0 "$pid" 2>/dev/null; then
    kill "$pid"
    for _ in $(seq 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -0 "$pid" 2>/dev/null && kill -9 "$pid"
    echo "stopped $name (pid $pid)"
  fi
  rm -f "$file"
}

# True while the process a pid file names is alive.
alive() {
  [[ -s $1 ]] && kill -0 "$(<"$1")" 2>/dev/null
}

if [[ ${1:-} == stop ]]; then
  stop_pidfile "$slurmd_pid" slurmd
  stop_pidfile "$ctld_pid" slurmctld
  stop_pidfile "$munge_pid" munged
  exit 0
fi

# The node's state as sinfo reports it ("idle", "mixed", "down*", ...), empty when the
# controller cannot be reached.
node_state() {
  timeout 10 sinfo -h -n "$node" -o %T 2>/dev/null | head -n1 || true
}

usable() {
  case $(node_state) in
  idle | mixed | allocated | completing) return 0 ;;
  *) return 1 ;;
  esac
}

if command -v sinfo >/dev/null && alive "$ctld_pid" && alive "$slurmd_pid" && usable; then
  echo "slurm cluster already up: node $node is $(node_state)"
  exit 0
fi

# Packages: Debian 12 / Ubuntu names. Installed only when missing, so a re-run is offline.
packages=(slurmctld slurmd slurm-client munge)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  command -v apt-get >/dev/null || die "missing packages ${missing[*]} and no apt-get to install them"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  # The packages' scripts would start the daemons through init.d before slurm.conf exists
  # (and munged as the package sees fit); this script starts them itself, so forbid that
  # for the install, as Debian's policy-rc.d mechanism allows, unless a policy is in place.
  policy=/usr/sbin/policy-rc.d
  if [[ ! -e $policy ]]; then
    printf '#!/bin/sh\n# Temporary: written by hexevo scripts/slurm-cluster.sh\nexit 101\n' >"$policy"
    chmod 0755 "$policy"
    trap 'rm -f "$policy"' EXIT
  fi
  apt-get install -y --no-install-recommends "${missing[@]}"
  if [[ $(trap -p EXIT) ]]; then
    rm -f "$policy"
    trap - EXIT
  fi
fi

# Munge: the authentication Slurm's daemons and clients share. The package normally creates
# the key; make one if it did not.
if [[ ! -s /etc/munge/munge.key ]]; then
  mkdir -p /etc/munge
  if command -v mungekey >/dev/null; then
    mungekey --create --keyfile=/etc/munge/munge.key --force
  else
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none
  fi
fi
chown -R munge:munge /etc/munge
chmod 0700 /etc/munge
chmod 0400 /etc/munge/munge.key
mkdir -p "$munge_run" /var/lib/munge /var/log/munge
chown munge:munge "$munge_run" /var/lib/munge /var/log/munge
chmod 0755 "$munge_run"
if ! alive "$munge_pid"; then
  rm -f "$munge_pid" "$munge_run/munge.socket.2"*
  runuser -u munge -- /usr/sbin/munged --pid-file="$munge_pid"
  for _ in $(seq 50); do
    alive "$munge_pid" && [[ -S $munge_run/munge.socket.2 ]] && break
    sleep 0.1
  done
  alive "$munge_pid" || die "munged did not start (see /var/log/munge/munged.log)"
fi
munge -n | unmunge >/dev/null || die "munge cannot encode and decode a credential"

# slurm.conf: this host is the controller and the one node, with all its CPUs.
if [[ -e $conf ]] && ! grep -qF "$marker" "$conf"; then
  die "$conf exists and was not written by this script; not overwriting a real cluster's configuration"
fi
mkdir -p "$conf_dir" "$run_dir" "$state_dir" "$spool_dir" "$log_dir"
tmp=$(mktemp "$conf_dir/.slurm.conf.XXXXXX")
cat >"$tmp" <<EOF
$marker
# A one-node cluster: $node is both controller and compute node.
ClusterName=hexevo
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
# No systemd or cgroups: plain process tracking, no task binding.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
# No slurmdbd: no accounting, no sacct.
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
StateSaveLocation=$state_dir
SlurmdSpoolDir=$spool_dir
SlurmctldPidFile=$ctld_pid
SlurmdPidFile=$slurmd_pid
SlurmctldLogFile=$log_dir/slurmctld.log
SlurmdLogFile=$log_dir/slurmd.log
SlurmctldTimeout=30
SlurmdTimeout=30
MinJobAge=30
# hexevo sweeps allow up to 99 999 tasks; Slurm's default caps an array at 1001.
MaxArraySize=100000
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=main Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
chmod 0644 "$tmp"
mv -f "$tmp" "$conf"

if ! alive "$ctld_pid"; then
  rm -f "$ctld_pid"
  /usr/sbin/slurmctld
fi
if ! alive "$slurmd_pid"; then
  rm -f "$slurmd_pid"
  /usr/sbin/slurmd
fi

# Wait for slurmd to register; a node left DOWN by an earlier unclean stop is resumed.
for i in $(seq 120); do
  usable && break
  state=$(node_state)
  if [[ $state == down* || $state == drain* ]] && ((i % 10 == 5)); then
    scontrol update NodeName="$node" State=RESUME 2>/dev/null || true
  fi
  sleep 0.5
done
if ! usable; then
  echo "slurm-cluster.sh: node $node did not become idle (state: '$(node_state)')" >&2
  tail -n 20 "$log_dir/slurmctld.log" "$log_dir/slurmd.log" >&2 || true
  exit 1
fi
echo "slurm cluster up: node $node is $(node_state) with $(nproc) CPUs"
