#!/usr/bin/env bash
# A 40-field sweep through Slurm job arrays on a single-node cluster started here as an
# admin would start one (all of it under a temporary folder, stopped at the end, also on
# failure): a munge key and munged on a private socket; a slurm.conf for this host with 2
# CPUs, on two free ports; slurmctld and slurmd as root.  scripts/slurm/sweep.sbatch is
# submitted as a 4-task array (sbatch --array=0-3 --wait: task I runs shard I/4 with one
# worker), the shards are merged, and the result is compared with the local sweep:
# fields.jsonl byte for byte, sweep.json too but for "jobs" and "wall_seconds".  Then a
# task whose shard was cut short (its last 4 records gone, a partial one in their place) is
# submitted again alone (--array=2, SWEEP_SHARDS=4): it resumes, and the merge is the same.
set -u
cd "$(dirname "$0")/../.."
[ "$(id -u)" -eq 0 ] || { echo "SKIP: munged and slurmd are started as root here"; exit 77; }
tmp=$(mktemp -d)
. tests/sweep/sweep_lib.sh
for p in mungekey munged munge slurmctld slurmd sbatch scontrol sinfo; do
  command -v $p > /dev/null || fail "$p not installed (scripts/deps.sh installs munge and slurm-wlm)"
done
C=$tmp/cluster
mkdir -p "$C/munge" "$C/state" "$C/spool" "$C/log"
export SLURM_CONF=$C/slurm.conf
stop_cluster() {
  # slurmctld and slurmd by their pid files; munged by its socket (only what was started here)
  if [ -f "$C/slurmctld.pid" ] || [ -f "$C/slurmd.pid" ]; then timeout 10 scontrol shutdown > /dev/null 2>&1; fi
  for f in "$C/slurmd.pid" "$C/slurmctld.pid" "$C/munge/munged.pid"; do
    [ -f "$f" ] || continue
    pid=$(cat "$f")
    [ "$f" = "$C/munge/munged.pid" ] && munged --stop --socket="$C/munge/socket" > /dev/null 2>&1
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2> /dev/null
  done
  rm -rf "$tmp"
}
trap stop_cluster EXIT
trap 'exit 143' TERM INT HUP # the EXIT trap stops the cluster then too
show_logs() { for f in "$C"/log/*.log "$tmp"/slurm-*.out; do [ -f "$f" ] && { echo "--- $f"; tail -n 15 "$f"; }; done; }

# munge: a key of its own and a private socket (the folder others must be able to traverse)
mungekey --create --keyfile="$C/munge/munge.key" > /dev/null 2>&1 || fail "mungekey"
chmod 711 "$C/munge"
munged --force --socket="$C/munge/socket" --key-file="$C/munge/munge.key" \
  --pid-file="$C/munge/munged.pid" --seed-file="$C/munge/seed" --log-file="$C/log/munged.log" ||
  fail "munged did not start: $(tail -3 "$C/log/munged.log")"
munge -S "$C/munge/socket" -n | unmunge -S "$C/munge/socket" > /dev/null || fail "munge round trip"

read -r p1 p2 < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
host=$(hostname -s)
cat > "$SLURM_CONF" <<EOF2
ClusterName=snaketest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$p1
SlurmdPort=$p2
AuthType=auth/munge
AuthInfo=socket=$C/munge/socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$C/state
SlurmdSpoolDir=$C/spool
SlurmctldPidFile=$C/slurmctld.pid
SlurmdPidFile=$C/slurmd.pid
SlurmctldLogFile=$C/log/slurmctld.log
SlurmdLogFile=$C/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MailProg=/bin/true
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=sweep Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF2
slurmctld || { show_logs; fail "slurmctld did not start"; }
slurmd -N "$host" || { show_logs; fail "slurmd did not start"; }
for _ in $(seq 300); do
  [ "$(sinfo -h -o %T 2> /dev/null)" = idle ] && break
  sleep 0.1
done
[ "$(sinfo -h -o %T 2> /dev/null)" = idle ] || { show_logs; fail "the node is not idle after 30 s: $(sinfo 2>&1)"; }
echo "ok: cluster up: $(sinfo -h -o '%P %D node %N, %c CPUs, %T') (slurm $(sinfo -V | cut -d' ' -f2), ports $p1 $p2)"

small_scenario "$tmp/s.json"
K=40 N=4
$RUN --sweep "$tmp/s.json" --seeds $K --jobs 2 --out "$tmp/local" -q || fail "local sweep: exit $?"
t0=$(date +%s.%N)
jid=$(SNAKE_RUN=$PWD/build/bin/snake-run timeout 600 sbatch --parsable --wait --array=0-$((N - 1)) \
  --cpus-per-task=1 -D "$PWD" -o "$tmp/slurm-%A_%a.out" \
  scripts/slurm/sweep.sbatch "$tmp/s.json" $K "$tmp/sweep")
rc=$?
t1=$(date +%s.%N)
[ $rc -eq 0 ] || { show_logs; fail "sbatch --wait: exit $rc (job $jid)"; }
scontrol show job "$jid" -o 2> /dev/null | sed -n 's/.*\(ArrayTaskId=[0-9]*\).*\(JobState=[A-Z]*\).*\(RunTime=[0-9:]*\).*\(NodeList=[^ ]*\).*/  \1 \2 \3 \4/p'
for ((i = 0; i < N; i++)); do
  [ "$(records "$tmp/sweep/shard-$i")" -eq $((K / N)) ] || { show_logs; fail "shard $i: $(records "$tmp/sweep/shard-$i") records"; }
  echo "  task $i: $(grep '^sweep ' "$tmp/slurm-${jid}_$i.out")"
done
$RUN --merge "$tmp"/sweep/shard-* --out "$tmp/sweep" -q || fail "merge: exit $?"
same_results "$tmp/sweep" "$tmp/local" "the Slurm sweep merged"
printf 'ok: job %s, %d tasks, %.1f s from submission to the end of the array; merged: fields.jsonl and sweep.json as the local sweep'"'"'s\n' "$jid" $N "$(awk "BEGIN { print $t1 - $t0 }")"
results_of "$tmp/sweep/sweep.json" | python3 -c 'import json,sys; s=json.loads(sys.stdin.read()); print("  %d fields: %d reached without contact, %d with contact, median time to goal %.1f s" % (s["fields"], s["success"], s["collisions"], s["time_to_goal"]["median"]))'

# task 2 cut short and submitted again alone: it runs the 4 fields missing
head -n 7 "$tmp/sweep/shard-2/fields.jsonl" > "$tmp/cut" # the header and 6 records
printf '{"field":34,"seed":37,"sta' >> "$tmp/cut"
mv "$tmp/cut" "$tmp/sweep/shard-2/fields.jsonl"
jid2=$(SNAKE_RUN=$PWD/build/bin/snake-run timeout 600 sbatch --parsable --wait --array=2 \
  --export=ALL,SWEEP_SHARDS=$N --cpus-per-task=1 -D "$PWD" -o "$tmp/slurm-%A_%a.out" \
  scripts/slurm/sweep.sbatch "$tmp/s.json" $K "$tmp/sweep")
rc=$?
[ $rc -eq 0 ] || { show_logs; fail "sbatch --wait --array=2: exit $rc (job $jid2)"; }
grep -q "resuming: 6 of 10 fields done (a partial last record dropped), 4 to run" "$tmp/slurm-${jid2}_2.out" ||
  { show_logs; fail "task 2 submitted again did not resume its shard"; }
$RUN --merge "$tmp"/sweep/shard-* --out "$tmp/sweep" -q || fail "merge: exit $?"
same_results "$tmp/sweep" "$tmp/local" "the Slurm sweep with task 2 submitted again"
echo "ok: task 2 cut short, submitted again (job $jid2): $(grep -o 'resuming: .*' "$tmp/slurm-${jid2}_2.out"); merged: the same bytes"
