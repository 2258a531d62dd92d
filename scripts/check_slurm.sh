#!/usr/bin/env bash
# Checks experiments/cluster/run.sbatch on a real Slurm: sets up a one-node Slurm on this machine
# (Debian's slurm-wlm and munge, root only; not part of CI), submits the batch script for the
# MPI test's 40-case experiment on 2 tasks, compares its records with a one-process run, then
# submits it again, stops it with a SIGTERM (what Slurm sends at the time limit) and finishes it
# with RESUME=--resume. Exit 0 when every step holds.
#
#   bash scripts/check_slurm.sh          (after scripts/build.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
cti=$root/build/experiments/cti
exp=$root/tests/cluster/long_sweep.yaml
[ -x "$cti" ] || { echo "check_slurm: build cti first (bash scripts/build.sh)" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || { echo "check_slurm: sets up Slurm daemons, run as root" >&2; exit 1; }

if ! command -v slurmctld >/dev/null; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends slurm-wlm munge
fi
host=$(hostname)
cpus=$(nproc)
if ! sinfo >/dev/null 2>&1; then
  mkdir -p /var/spool/slurmctld /var/spool/slurmd /var/log/slurm /run/munge
  cat >/etc/slurm/slurm.conf <<EOF
ClusterName=cti-check
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  chown -R munge:munge /etc/munge /run/munge /var/lib/munge /var/log/munge
  pgrep -x munged >/dev/null || su -s /bin/sh munge -c /usr/sbin/munged
  pgrep -x slurmctld >/dev/null || /usr/sbin/slurmctld
  pgrep -x slurmd >/dev/null || /usr/sbin/slurmd
  for _ in $(seq 30); do sinfo -h -o %T 2>/dev/null | grep -q idle && break; sleep 1; done
fi
sinfo

work=$(mktemp -d /tmp/cti_check_slurm.XXXXXX)
submit() {  # OUT [RESUME]: submits run.sbatch on 2 tasks of this node, prints the job id
  CTI=$cti EXPERIMENT=$exp OUT=$1 RESUME=${2:-} sbatch --parsable --chdir="$work" --output="$work/job-%j.log" \
    --nodes=1 --ntasks-per-node=2 --cpus-per-task=1 --time=00:10:00 experiments/cluster/run.sbatch
}
wait_job() { while squeue -h -j "$1" 2>/dev/null | grep -q .; do sleep 1; done; }
fail() { echo "check_slurm: $*" >&2; exit 1; }

"$cti" run "$exp" --out "$work/one" --jobs 2 --no-figures >/dev/null 2>&1
# The records without what depends on wall time, one per line, sorted.
reproducible() {
  python3 - "$1" <<'EOF'
import json, sys
for line in sorted(open(sys.argv[1] + "/runs.jsonl")):
    r = json.loads(line)
    for k in ("wall_s", "finished"): r.pop(k)
    for k in [m for m in r["metrics"] if m.startswith("planner_ms")]: r["metrics"].pop(k)
    print(json.dumps(r, sort_keys=True))
EOF
}

job=$(submit "$work/full")
wait_job "$job"
grep -q "40 of 40 cases recorded" "$work/job-$job.log" || fail "the batch job did not complete: $(tail "$work/job-$job.log")"
grep -q "on 2 MPI ranks" "$work/job-$job.log" || fail "the batch job did not run on 2 ranks"
diff <(reproducible "$work/one" | sort) <(reproducible "$work/full" | sort) >/dev/null ||
  fail "the batch job's records differ from the one-process run's"
echo "check_slurm: run.sbatch on 2 tasks gave the one-process records"

job=$(submit "$work/stopped")
until [ -s "$work/stopped/runs.jsonl" ]; do sleep 0.2; done
scancel --signal=TERM "$job"
wait_job "$job"
grep -q "terminated (SIGTERM)" "$work/job-$job.log" || fail "no word of the SIGTERM: $(tail "$work/job-$job.log")"
n=$(wc -l <"$work/stopped/runs.jsonl")
[ "$n" -lt 40 ] || fail "the stopped job recorded every case"
job=$(submit "$work/stopped" --resume)
wait_job "$job"
grep -q "40 of 40 cases recorded" "$work/job-$job.log" || fail "the resumed job did not complete: $(tail "$work/job-$job.log")"
diff <(reproducible "$work/one" | sort) <(reproducible "$work/stopped" | sort) >/dev/null ||
  fail "the stopped and resumed job's records differ from the one-process run's"
echo "check_slurm: stopped by SIGTERM after $n of 40 cases; RESUME=--resume completed it with the one-process records"
rm -rf "$work"
