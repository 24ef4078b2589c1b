#!/usr/bin/env bash
# A real LCM lockstep run (snake-sim --pose with snake-ctrl) recorded by lcm-logger renders to
# the same snapshot bytes as that run's own log.csv: the LCM reader (SNAKE_POSE, eventlog API)
# and the CSV reader give the same poses.  Exit 77 (skip) without lcm-logger.
set -u
cd "$(dirname "$0")/../.."
BIN=build/bin
command -v lcm-logger >/dev/null || { echo "lcm-logger missing (liblcm-bin)"; exit 77; }
for p in snake-sim snake-ctrl snake-render; do
  [ -x "$BIN/$p" ] || { echo "FAIL: $BIN/$p not built"; exit 1; }
done
SCN=scenarios/tuned_heading_45.json
[ -f "$SCN" ] || SCN=scenarios/paper_heading_45.json
WORK=$(mktemp -d /tmp/test_lcm_logger_render.XXXXXX)
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done; rm -rf "$WORK"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
# A port of this test's own (ttl=0: the host only), away from the range tests/bus uses.
PORT=$(( 40000 + ($$ % 20000) ))
URL="udpm://239.255.76.67:${PORT}?ttl=0"

# UDP multicast drops datagrams when a receiver is descheduled longer than its socket buffer
# lasts (a lockstep run publishes as fast as it runs): the logger asks for a 4 MB buffer (the
# kernel caps it at net.core.rmem_max), and a recording that lost poses is made again, up to
# RECORD_TRIES times, each loss printed.  The comparison below needs every pose.
RECORD_TRIES=3
record() {
  rm -rf "$WORK/run.lcmlog" "$WORK/sim"
  lcm-logger --lcm-url="${URL}&recv_buf_size=4194304" --channel='SNAKE_POSE' --force \
    "$WORK/run.lcmlog" >"$WORK/logger.out" 2>&1 &
  LOGGER=$!; PIDS+=($LOGGER)
  sleep 0.5 # the logger subscribes before the run starts
  $BIN/snake-ctrl --bus "lcm:$URL" --lockstep "$SCN" --duration 3 --quiet &
  CTRL=$!; PIDS+=($CTRL)
  $BIN/snake-sim --bus "lcm:$URL" --lockstep "$SCN" --duration 3 --pose --out "$WORK/sim" --quiet \
    || fail "snake-sim exited $?"
  wait "$CTRL" || fail "snake-ctrl exited $?"
  sleep 0.5
  kill -INT "$LOGGER"; wait "$LOGGER" 2>/dev/null
  PIDS=()
  [ -s "$WORK/run.lcmlog" ] || fail "lcm-logger wrote nothing"
  rows=$(( $(wc -l < "$WORK/sim/log.csv") - 1 ))
  poses=$(grep -a -o SNAKE_POSE "$WORK/run.lcmlog" | wc -l)
  echo "log.csv rows: $rows, SNAKE_POSE events recorded: $poses"
  [ "$poses" -le "$rows" ] || fail "recorded $poses poses for $rows periods (more than were sent)"
  [ "$poses" -eq "$rows" ]
}
try=1
until record; do
  [ $try -lt $RECORD_TRIES ] || fail "recorded $poses poses for $rows periods in each of $RECORD_TRIES recordings"
  echo "the logger lost $((rows - poses)) of $rows datagrams: recording again"
  try=$((try + 1))
done

$BIN/snake-render "$WORK/run.lcmlog" --out "$WORK/lcm" --summary "$WORK/sim/summary.json" \
  --no-frames --snapshot-size 800 -q || fail "snake-render on the LCM log exited $?"
$BIN/snake-render "$WORK/sim/log.csv" --out "$WORK/csv" --no-frames --snapshot-size 800 -q \
  || fail "snake-render on log.csv exited $?"
cmp "$WORK/lcm/snapshot.png" "$WORK/csv/snapshot.png" || fail "LCM and CSV snapshots differ"
echo "ok: the lcm-logger recording renders to the same bytes as log.csv"
