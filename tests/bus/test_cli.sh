#!/usr/bin/env bash
# The bus programs' command lines: --help exits 0 with usage and examples; bad arguments,
# a refused LCM URL, a missing or bad scenario exit 2 with a one-line message naming the
# problem; a CAN interface that cannot be opened exits 1 saying what to do.
. "$(dirname "$0")/lib.sh"
SCN=scenarios/paper_heading_45.json
need $BIN/snake-ctrl $BIN/snake-sim $BIN/snake-busload $BIN/snake-canframe "$SCN"

expect() { # want_rc pattern cmd...
  local want=$1 pat=$2; shift 2
  out=$("$@" 2>&1); rc=$?
  [ "$rc" -eq "$want" ] || fail "$*: exit $rc, want $want: $(echo "$out" | head -2)"
  echo "$out" | grep -q -- "$pat" || fail "$*: no '$pat' in: $(echo "$out" | head -3)"
  echo "ok: $* -> $rc"
}
for p in snake-ctrl snake-busload snake-canframe; do expect 0 "xample" $BIN/$p --help; done
expect 0 "snake-sim --bus" $BIN/snake-sim --help
expect 2 "exactly one of --lockstep, --realtime" $BIN/snake-ctrl --bus lcm "$SCN"
expect 2 "exactly one of --lockstep, --realtime" $BIN/snake-sim --bus lcm --lockstep --realtime "$SCN" --out "$WORK/x"
expect 2 "are allowed" $BIN/snake-ctrl --bus lcm:udpm://10.1.2.3:7667?ttl=0 --lockstep "$SCN"
expect 2 "are allowed" $BIN/snake-sim --bus lcm:udpm://239.255.76.67:7667?ttl=3 --lockstep "$SCN" --out "$WORK/x"
expect 2 "expected can:IFACE" $BIN/snake-ctrl --bus vcan0 --lockstep "$SCN"
expect 2 "no scenario" $BIN/snake-ctrl --bus lcm --lockstep
expect 2 "needs a SCENARIO" $BIN/snake-sim --bus lcm --lockstep --out "$WORK/x"
expect 2 "needs --out DIR" $BIN/snake-sim --bus lcm --lockstep "$SCN"
# --out-dir: the deprecated name of --out, still working, said once on stderr
out=$($BIN/snake-sim --bus lcm:memq:// --lockstep "$SCN" --out-dir "$WORK/dep" --out-dir "$WORK/dep" --timeout 0.2 --duration 0.01 2>&1 >/dev/null)
[ "$(echo "$out" | grep -c -- '--out-dir is deprecated: use --out')" -eq 1 ] || fail "--out-dir warning: $out"
echo "ok: --out-dir deprecated, said once"
expect 2 "nosuch.json" $BIN/snake-ctrl --bus lcm --lockstep "$WORK/nosuch.json"
printf '{ "preset": "paper", "timing": { "durtion": 5 } }\n' > "$WORK/bad.json"
expect 2 "durtion" $BIN/snake-sim --bus lcm --lockstep "$WORK/bad.json" --out "$WORK/x"
expect 2 "--timeout: -1 s is not a positive duration" $BIN/snake-ctrl --bus lcm --lockstep "$SCN" --timeout -1
expect 2 "torque-timeout" $BIN/snake-sim --bus lcm --realtime "$SCN" --out "$WORK/x" --torque-timeout -1
expect 1 "ip link add dev snkbogus0 type vcan && ip link set up snkbogus0" $BIN/snake-ctrl --bus can:snkbogus0 --lockstep "$SCN"
expect 1 "ip link add dev snkbogus0 type vcan && ip link set up snkbogus0" $BIN/snake-sim --bus can:snkbogus0 --realtime "$SCN" --out "$WORK/x"
[ ! -e "$WORK/x/log.csv" ] || fail "a failed start left $WORK/x/log.csv"
# a refused scenario leaves nothing in the output folder, not even temporary files
mkdir -p "$WORK/refused"
expect 2 "lockstep only" $BIN/snake-sim --bus lcm:memq:// --realtime scenarios/paper_nav.json --out "$WORK/refused"
printf '{ "preset": "paper", "gait": { "phi_max_deg": 10 } }\n' > "$WORK/phi.json"
expect 2 "gait.alpha_deg: 15 deg is above gait.phi_max_deg 10 deg" $BIN/snake-sim --bus lcm:memq:// --lockstep "$WORK/phi.json" --out "$WORK/refused"
expect 2 "gait.alpha_deg" $BIN/snake-ctrl --bus lcm:memq:// --lockstep "$WORK/phi.json"
[ -z "$(ls -A "$WORK/refused")" ] || fail "a refused scenario left files: $(ls -A "$WORK/refused")"
expect 2 "not a number" $BIN/snake-busload --rate fast
expect 1 "OVER THE LIMIT" $BIN/snake-busload --rate 1000
expect 2 "needs --heading" $BIN/snake-canframe nav --speed 0.1
expect 2 "not a frame" sh -c "echo hello | $BIN/snake-canframe decode"
# decode accepts exactly ID#HEX (1-3 hex digits, 11 bits; whole bytes, at most 8; nothing after)
expect 0 "NAV_CMD heading=1.0000" $BIN/snake-canframe decode 010#8D10E803E803
expect 0 "NAV_CMD heading=1.0000" sh -c "echo '(1.000) vcan0 010#8D10E803E803' | $BIN/snake-canframe decode"
for bad in 0x10#8D10 +10#8D 010#8D1 010#8D10E803E803zz '010#8D10E803E803 x' \
           010#001122334455667788 1234#00 800#00 '#00'; do
  expect 2 "is not ID#HEX" $BIN/snake-canframe decode "$bad"
done
echo "ok: command lines"
