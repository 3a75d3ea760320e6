#!/usr/bin/env bash
# The farm integration test: a real single-node Slurm (munge with a generated
# key, slurmctld and slurmd from a generated slurm.conf, loopback only), all
# inside a temporary folder and stopped by pid on exit.
#
#   slurm_farm_test.sh SMEAR SCENE_DIR
#
# 1. A shot of 8 frames in 4 array tasks must give frames bit-identical (every
#    pixel of every channel) to a single-process render of the same range.
# 2. Killing one task mid-frame leaves no damaged frame under a final name,
#    and resubmitting the same job completes the shot, again bit-identical.
# Exit 77 (ctest's skip code here) only when slurmctld cannot start.
set -uo pipefail
smear=$(readlink -f "$1")
scene_src=$2
work=$(mktemp -d /tmp/smear-farm-test.XXXXXX)
pids=()

stop_daemons() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
  done
}
cleanup() { stop_daemons; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; for f in "$work"/log/*.log; do echo "--- $f" >&2; tail -n 20 "$f" >&2; done; exit 1; }
skip() { echo "SKIP: $*" >&2; exit 77; }

for tool in munged mungekey slurmctld slurmd sbatch squeue scancel; do
  command -v "$tool" >/dev/null || skip "$tool is not installed (scripts/setup.sh installs slurm-wlm and munge)"
done

# --- a private Slurm --------------------------------------------------------
mkdir -p "$work"/{munge,state,spool,log}
chmod 700 "$work/munge"
mungekey --create --keyfile="$work/munge/munge.key" || skip "mungekey could not create a key"
chmod 400 "$work/munge/munge.key"
munged --key-file="$work/munge/munge.key" --socket="$work/munge/munge.sock" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/log/munged.log" \
  --seed-file="$work/munge/seed" --force || skip "munged did not start"
for _ in $(seq 50); do [ -s "$work/munge/munged.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$work/munge/munged.pid")")

# Ports chosen per run so two runs (or a real Slurm) on one machine do not clash.
port=$((20000 + (RANDOM % 20000) * 2))
host=$(hostname -s)
cat >"$work/slurm.conf" <<CONF
ClusterName=smeartest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.sock
CredType=cred/munge
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
ReturnToService=2
InactiveLimit=0
KillWait=2
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld -f "$SLURM_CONF" -i || skip "slurmctld could not start (see $work/log/slurmctld.log)"
for _ in $(seq 100); do [ -s "$work/slurmctld.pid" ] && break; sleep 0.1; done
[ -s "$work/slurmctld.pid" ] || skip "slurmctld did not write its pid file"
pids+=("$(cat "$work/slurmctld.pid")")
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 100); do [ -s "$work/slurmd.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$work/slurmd.pid")")
for _ in $(seq 150); do sinfo --noheader -o %t 2>/dev/null | grep -q idle && break; sleep 0.2; done
sinfo --noheader -o %t | grep -q idle || fail "the node never became idle: $(sinfo 2>&1)"
echo "slurm up: slurmctld ${pids[1]}, slurmd ${pids[2]}, munged ${pids[0]}"

# --- the shot ---------------------------------------------------------------
# Outside /tmp: a farm render warns about node-local paths, and a real cluster's
# nodes would not see them; here every "node" is this machine.
shot=$(mktemp -d "$PWD/farm-shot.XXXXXX")
trap 'cleanup; rm -rf "$shot"' EXIT
cp -r "$scene_src"/. "$shot/"
scene=$shot/scene.toml
frames=1-8

"$smear" render "$scene" --frames $frames --out "$shot/single/f.####.exr" --quiet \
  || fail "single-process render failed"

same_as_single() {  # every frame of $1 bit-identical to the single-process render $2
  local dir=$1 single=${2:-$shot/single} f
  for f in $(seq 1 8); do
    name=$(printf 'f.%04d.exr' "$f")
    [ -f "$dir/$name" ] || fail "$dir/$name is missing"
    "$smear" diff "$single/$name" "$dir/$name" --fail 0 --warn 0 >"$work/diff.txt" 2>&1 \
      || { cat "$work/diff.txt" >&2; fail "$dir/$name differs from the single-process render"; }
  done
}

# 1. Four tasks, submitted and waited for.
"$smear" farm slurm "$scene" --frames $frames --tasks 4 --out "$shot/farm/f.####.exr" \
  --submit --wait --poll-seconds 0.5 >"$work/farm1.txt" 2>&1 \
  || { cat "$work/farm1.txt" >&2; fail "farm render 1 did not complete every frame"; }
cat "$work/farm1.txt"
grep -q "8 of 8 frames done" "$work/farm1.txt" || fail "farm 1 report: $(cat "$work/farm1.txt")"
same_as_single "$shot/farm"
echo "part 1: 8 frames in 4 tasks, bit-identical to the single-process render"

# 2. Kill task 2 while it renders its first frame, then resubmit. At the
# scene's 24 spp a frame takes ~20 ms, less than scancel needs to land, so
# this part renders 600 spp (~0.5 s a frame) and has its own single-process
# render to compare with.
slow=(--spp 600)
"$smear" render "$scene" --frames $frames --out "$shot/single2/f.####.exr" --quiet "${slow[@]}" \
  || fail "single-process render 2 failed"
"$smear" farm slurm "$scene" --frames $frames --tasks 4 --out "$shot/farm2/f.####.exr" \
  "${slow[@]}" --submit >"$work/farm2.txt" 2>&1 || { cat "$work/farm2.txt" >&2; fail "farm submit 2"; }
job=$(sed -n 's/^submitted job \([0-9]*\).*/\1/p' "$work/farm2.txt")
[ -n "$job" ] || fail "no job id in: $(cat "$work/farm2.txt")"
killed=0
for _ in $(seq 1200); do
  # Task 2 renders frames 3 and 4: kill it once frame 3's temporary file
  # exists, half a second before the frame can be complete.
  if compgen -G "$shot/farm2/.f.0003.tmp-*" >/dev/null; then
    scancel --signal=KILL --full "${job}_2" && killed=1
    break
  fi
  sleep 0.05
done
[ $killed = 1 ] || fail "task 2 was never seen running"
for _ in $(seq 600); do
  [ -z "$(squeue --noheader -j "$job" -o %i 2>/dev/null)" ] && break; sleep 0.2
done
"$smear" farm status "$shot/farm2/f.####.exr" --frames $frames --scene "$scene" "${slow[@]}" \
  >"$work/status.txt"
status_rc=$?
cat "$work/status.txt"
[ $status_rc = 1 ] || fail "farm status should report an incomplete shot after the kill"
grep -q "damaged" "$work/status.txt" && grep -Eq "^ +[0-9]+ damaged" "$work/status.txt" \
  && fail "a killed task left a damaged frame under its final name"
grep -Eq "^ +[34] missing" "$work/status.txt" || fail "task 2's frames (3, 4) should be missing"

"$smear" farm slurm "$scene" --frames $frames --tasks 4 --out "$shot/farm2/f.####.exr" \
  "${slow[@]}" --submit --wait --poll-seconds 0.5 >"$work/farm3.txt" 2>&1 \
  || { cat "$work/farm3.txt" >&2; fail "the resubmission did not complete the shot"; }
cat "$work/farm3.txt"
job3=$(sed -n 's/^submitted job \([0-9]*\).*/\1/p' "$work/farm3.txt")
# The resubmitted job rendered only what the kill left undone: the frames
# status reported missing (3 and 4; only 4 if frame 3 was somehow finished
# before the kill landed).
rendered=$(cat "$shot/farm2/farm/logs/${job3}"_*.log | sed -n 's/^frame \([0-9]*\) (.*/\1/p' | sort -n | tr '\n' ' ')
undone=$(sed -n 's/^ *\([34]\) missing .*/\1/p' "$work/status.txt" | sort -n | tr '\n' ' ')
[ "$rendered" = "$undone" ] \
  || fail "the resubmission rendered frames [$rendered], expected only the missing [$undone]"
same_as_single "$shot/farm2" "$shot/single2"
echo "part 2: killed task 2 mid-frame; the resubmission completed the shot, bit-identical"
echo PASS
