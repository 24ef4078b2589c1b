#!/usr/bin/env bash
# A sweep's results stream to DIR/fields.jsonl, a record per field as it finishes:
#  - killed (SIGKILL) half-way, its workers end with it; a partial last record (a write
#    cut short) is dropped; the same command resumes: it runs only the fields missing
#    (a finished record altered beforehand stays as it was: not run again) and ends with
#    the uninterrupted sweep's fields.jsonl, byte for byte, and its sweep.json (but for
#    "jobs" and "wall_seconds");
#  - interrupted (SIGINT to the process group, as ^C does), its counts agree: ran = the
#    per-field records = the journal's records = the printed "N ran", no interrupted field
#    among the outcomes, success + timeouts + failures + completed-with-contact = ran;
#  - --resume refuses a folder without results, another sweep's, and a damaged record.
set -u
cd "$(dirname "$0")/../.."
tmp=$(mktemp -d); trap 'kill -KILL ${sweep_pid:-} 2>/dev/null; rm -rf "$tmp"' EXIT
. tests/sweep/sweep_lib.sh
small_scenario "$tmp/s.json"
K=12
SW=(--sweep "$tmp/s.json" --seeds $K --jobs 2)
$RUN "${SW[@]}" --out "$tmp/ref" -q || fail "uninterrupted sweep: exit $?"
# wait_records DIR N: until DIR/fields.jsonl has N field records (at most 120 s)
wait_records() {
  for _ in $(seq 1200); do
    [ -f "$1/fields.jsonl" ] && [ "$(records "$1")" -ge "$2" ] && return 0
    sleep 0.1
  done
  fail "$1: fewer than $2 records after 120 s"
}

# --- SIGKILL half-way, resumed
setsid $RUN "${SW[@]}" --out "$tmp/k" -q & sweep_pid=$!
wait_records "$tmp/k" $((K / 2))
kill -KILL $sweep_pid; wait $sweep_pid 2>/dev/null; killed=$sweep_pid; sweep_pid=
sleep 0.5 # the workers get SIGKILL when their parent dies (PR_SET_PDEATHSIG)
live=$(ps -o stat= --sid $killed | grep -vc '^Z')
[ "$live" -eq 0 ] || fail "$live worker processes still running after the sweep was killed"
done1=$(records "$tmp/k")
[ "$done1" -lt $K ] || fail "the sweep had finished before it was killed ($done1 records)"
cp -r "$tmp/k" "$tmp/k2"
printf '{"field":11,"seed":14,"status":"ran","compl' >> "$tmp/k/fields.jsonl" # a cut write
$RUN "${SW[@]}" --out "$tmp/k" > "$tmp/out" 2> "$tmp/err" || fail "resumed sweep: exit $?: $(cat "$tmp/err")"
grep -q "resuming: $done1 of $K fields done (a partial last record dropped), $((K - done1)) to run" "$tmp/err" ||
  fail "resumed: $(head -1 "$tmp/err")"
same_results "$tmp/k" "$tmp/ref" "killed and resumed"
echo "ok: killed with $done1 of $K fields done, no worker left; resumed: $(head -1 "$tmp/err" | sed 's/.*resuming: //')"
echo "ok: resumed: fields.jsonl and sweep.json as the uninterrupted sweep's"

# not run again: a finished record altered (valid checksum) survives the resumption
python3 - "$tmp/k2/fields.jsonl" <<'P'
import json, sys, zlib
lines = open(sys.argv[1]).read().splitlines()
r = json.loads(lines[1]); del r["crc"]; r["path_length"] = 99.0
body = json.dumps(r, separators=(",", ":"))[:-1]
lines[1] = body + ',"crc":"%08x"}' % zlib.crc32(body.encode())
open(sys.argv[1], "w").write("\n".join(lines) + "\n")
P
altered=$(python3 -c "import json,sys; print(json.loads(open(sys.argv[1]).read().splitlines()[1])['field'])" "$tmp/k2/fields.jsonl")
$RUN "${SW[@]}" --resume --out "$tmp/k2" -q || fail "--resume: exit $?"
python3 - "$tmp/k2/fields.jsonl" "$tmp/ref/fields.jsonl" "$altered" <<'P' || fail "the altered record"
import json, sys
got, ref, k = open(sys.argv[1]).read().splitlines(), open(sys.argv[2]).read().splitlines(), int(sys.argv[3])
assert len(got) == len(ref), (len(got), len(ref))
for g, r in zip(got, ref):
    if g != r:
        g = json.loads(g)
        assert g["field"] == k and g["path_length"] == 99.0, g   # the altered one only
        break
else:
    raise SystemExit("field %d was run again (its altered record replaced)" % k)
assert sum(g != r for g, r in zip(got, ref)) == 1
P
echo "ok: field $altered, finished before the kill (its record altered), was not run again"

# --- ^C (SIGINT to the process group) part-way: the counts agree
setsid $RUN "${SW[@]}" --out "$tmp/i" > "$tmp/out" 2> "$tmp/err" & sweep_pid=$!
wait_records "$tmp/i" 3
kill -INT -- -$sweep_pid; wait $sweep_pid; rc=$?; sweep_pid=
[ $rc -eq 130 ] || fail "interrupted sweep: exit $rc, want 130"
printed=$(sed -n 's/.*fields (\([0-9]*\) ran.*/\1/p' "$tmp/out")
shown=$(tr '\r' '\n' < "$tmp/err" | grep "fields:" | tail -1 | sed 's/.*] \([0-9]*\)\/.*/\1/')
python3 - "$tmp/i/sweep.json" "$(records "$tmp/i")" "$printed" "$shown" <<'P' || fail "counts of the interrupted sweep"
import json, sys
s = json.load(open(sys.argv[1]))
journal, printed, shown = int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
per = s["per_field"]
assert s["ran"] == len(per) == journal == printed == shown, \
    f"ran {s['ran']}, per_field {len(per)}, journal {journal}, printed {printed}, progress {shown}"
assert s["ran"] < s["fields"], "the sweep finished before the interrupt"
# every mission of this field ends in 14-21 s of its 60 s: an unfinished one was interrupted
assert all(f["outcome"] == "complete" for f in per), [f for f in per if f["outcome"] != "complete"]
assert s["timeouts"] == 0 and s["failures"] == 0, s
contact = sum(f["outcome"] == "complete" and f["collision_periods"] > 0 for f in per)
assert s["success"] + s["timeouts"] + s["failures"] + contact == s["ran"], s
assert s["collisions"] == sum(f["collision_periods"] > 0 for f in per)
print(f"ok: interrupted with {s['ran']} of {s['fields']} fields: sweep.json ran, per_field, the journal, "
      f"the printed report and the progress line all say {s['ran']}")
P
$RUN "${SW[@]}" --out "$tmp/i" -q || fail "resuming the interrupted sweep: exit $?"
same_results "$tmp/i" "$tmp/ref" "interrupted and resumed"
echo "ok: the interrupted sweep resumed to the uninterrupted one's results"

# --- refusals of --resume (exit 2, the file named)
$RUN "${SW[@]}" --resume --out "$tmp/none" -q 2> "$tmp/e"; rc=$?
[ $rc -eq 2 ] && grep -q "no sweep to resume" "$tmp/e" && [ ! -e "$tmp/none" ] || fail "--resume without results: exit $rc: $(cat "$tmp/e")"
echo "refused: $(cat "$tmp/e")"
cp -r "$tmp/k2" "$tmp/k3"
$RUN --sweep "$tmp/s.json" --seeds $((K + 1)) --jobs 2 --resume --out "$tmp/k3" -q 2> "$tmp/e"; rc=$?
[ $rc -eq 2 ] && grep -q "another sweep's results ($K fields, not $((K + 1)))" "$tmp/e" ||
  fail "--resume of another sweep: exit $rc: $(cat "$tmp/e")"
echo "refused: $(cat "$tmp/e")"
sed -i '3s/"obstacles":2/"obstacles":3/' "$tmp/k3/fields.jsonl" # breaks line 3's checksum
$RUN "${SW[@]}" --resume --out "$tmp/k3" -q 2> "$tmp/e"; rc=$?
[ $rc -eq 2 ] && grep -q "fields.jsonl:3: checksum mismatch" "$tmp/e" || fail "--resume of a damaged file: exit $rc: $(cat "$tmp/e")"
echo "refused: $(cat "$tmp/e")"
exit 0
