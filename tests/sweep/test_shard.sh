#!/usr/bin/env bash
# snake-run --sweep --shard I/N and --merge: a sweep of 14 fields split into N = 1, 2, 3, 7
# shards (field k in shard k mod N), the shards merged (folders in any order, one given
# twice): fields.jsonl byte for byte the unsharded sweep's, sweep.json too but for "jobs"
# and "wall_seconds" (of the run, not of its results).  Refusals: a shard missing, shards
# of another sweep, a field whose record differs between two folders, bad --shard values.
set -u
cd "$(dirname "$0")/../.."
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. tests/sweep/sweep_lib.sh
small_scenario "$tmp/s.json"
K=14
$RUN --sweep "$tmp/s.json" --seeds $K --jobs 2 --out "$tmp/ref" -q || fail "unsharded sweep: exit $?"
[ "$(records "$tmp/ref")" -eq $K ] || fail "unsharded: $(records "$tmp/ref") records, want $K"
for n in 1 2 3 7; do
  dirs=()
  # the shards two at a time (this machine has 2 cores), each with one worker
  for ((i = 0; i < n; i += 2)); do
    pids=()
    for j in $i $((i + 1)); do
      (( j < n )) || continue
      $RUN --sweep "$tmp/s.json" --seeds $K --jobs 1 --shard $j/$n --out "$tmp/n$n/$j" -q &
      pids+=($!)
    done
    for p in "${pids[@]}"; do wait $p || fail "a shard of $n: exit $?"; done
  done
  for ((i = n - 1; i >= 0; i--)); do # in reverse: the merge does not depend on the order
    want=$(( (K - i + n - 1) / n ))
    [ "$(records "$tmp/n$n/$i")" -eq $want ] || fail "shard $i/$n: $(records "$tmp/n$n/$i") records, want $want"
    # its fields are k mod n = i
    python3 - "$tmp/n$n/$i/fields.jsonl" $i $n <<'P' || fail "shard $i/$n: fields of another shard"
import json, sys
i, n = int(sys.argv[2]), int(sys.argv[3])
lines = open(sys.argv[1]).read().splitlines()
assert json.loads(lines[0])["shard"] == f"{i}/{n}"
ks = [json.loads(l)["field"] for l in lines[1:]]
assert ks == list(range(i, 14, n)), ks
P
    dirs+=("$tmp/n$n/$i")
  done
  $RUN --merge "${dirs[@]}" "${dirs[0]}" --out "$tmp/m$n" -q || fail "merge of $n shards: exit $?"
  same_results "$tmp/m$n" "$tmp/ref" "$n shards merged"
  echo "ok: $n shards ($(for d in "${dirs[@]}"; do printf '%s ' "$(records "$d")"; done)fields) merged: fields.jsonl and sweep.json as the unsharded sweep's"
done
grep '"jobs"\|"wall_seconds"' "$tmp/m3/sweep.json" | tr -d '\n'; echo " (merged: what the merge itself ran)"

# refusals: exit 2, one line naming the problem, no output folder
$RUN --merge "$tmp/n3/0" "$tmp/n3/2" --out "$tmp/x1" 2> "$tmp/e" -q; rc=$?
[ $rc -eq 2 ] && grep -q "5 of 14 fields are in none of the folders (1, 4, 7, 10, 13)" "$tmp/e" && [ ! -e "$tmp/x1" ] ||
  fail "a shard missing: exit $rc: $(cat "$tmp/e")"
echo "refused: $(cat "$tmp/e")"
$RUN --sweep "$tmp/s.json" --seeds 15 --jobs 1 --shard 6/7 --out "$tmp/other" -q || fail "shard of 15: exit $?"
$RUN --merge "$tmp/n7/"{0,1,2,3,4,5} "$tmp/other" --out "$tmp/x2" 2> "$tmp/e" -q; rc=$?
[ $rc -eq 2 ] && grep -q "another sweep than .* (15 fields, not 14)" "$tmp/e" && [ ! -e "$tmp/x2" ] ||
  fail "another sweep: exit $rc: $(cat "$tmp/e")"
echo "refused: $(cat "$tmp/e")"
# a record altered (with a valid checksum) in one copy of shard 1/2
mkdir -p "$tmp/alt"
python3 - "$tmp/n2/1/fields.jsonl" "$tmp/alt/fields.jsonl" <<'P'
import json, sys, zlib
lines = open(sys.argv[1]).read().splitlines()
r = json.loads(lines[1]); del r["crc"]; r["path_length"] += 0.5
body = json.dumps(r, separators=(",", ":"))[:-1]
lines[1] = body + ',"crc":"%08x"}' % zlib.crc32(body.encode())
open(sys.argv[2], "w").write("\n".join(lines) + "\n")
P
$RUN --merge "$tmp/n2/0" "$tmp/n2/1" "$tmp/alt" --out "$tmp/x3" 2> "$tmp/e" -q; rc=$?
[ $rc -eq 2 ] && grep -q "field 1 differs between" "$tmp/e" && [ ! -e "$tmp/x3" ] ||
  fail "a differing record: exit $rc: $(cat "$tmp/e")"
echo "refused: $(cat "$tmp/e")"
for bad in 3/3 1/0 -1/2 x 2 1/2/3; do
  $RUN --sweep "$tmp/s.json" --seeds 4 --shard "$bad" --out "$tmp/x4" > /dev/null 2> "$tmp/e"; rc=$?
  [ $rc -eq 2 ] && [ "$(wc -l < "$tmp/e")" -eq 2 ] && grep -q "^snake-run: --shard: " "$tmp/e" && [ ! -e "$tmp/x4" ] ||
    fail "--shard $bad: exit $rc: $(cat "$tmp/e")"
done
echo "refused: $(head -1 "$tmp/e") (and 3/3, 1/0, -1/2, x, 2)"
$RUN --sweep "$tmp/s.json" --seeds 4 --shard 0/2 > /dev/null 2> "$tmp/e"; rc=$?
[ $rc -eq 2 ] && grep -q -- "--out DIR is required" "$tmp/e" || fail "--shard without --out: exit $rc"
$RUN --merge --out "$tmp/x5" > /dev/null 2> "$tmp/e"; rc=$?
[ $rc -eq 2 ] && grep -q -- "no folder given" "$tmp/e" || fail "--merge without folders: exit $rc"
echo "ok: refusals"
