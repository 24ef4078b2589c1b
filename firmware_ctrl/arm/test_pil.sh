#!/usr/bin/env bash
# test_pil.sh: processor in the loop.  For every target of targets.sh: the PIL image
# (pil_main.c, the settings of the scenario compiled in by snake-fwconfig) runs in qemu
# under -icount; its UART is a unix socket (-chardev socket) that snake-sim opens as
# --bus slcan:SOCKET and drives in lockstep; the plant's log.csv must equal snake-run's
# byte for byte.  Prints, per target, the instructions per sc_step (min, median, max:
# board ticks measured around sc_step on the emulated board, each tick 10^9/tick_hz ns of
# virtual time, one instruction 2^shift ns) and the controller's share of the 2 ms period
# at the clock of targets.sh, counting one instruction per cycle.
#   PIL_DURATION  simulated seconds (default 2: qemu's serial input makes a period cost
#                 tens of milliseconds of wall time), or "full" for the scenario's own;
#   PIL_SCENARIO  (default tuned_heading_45)
#   PIL_TARGETS   targets to run (default: all)
# Exit 0 pass, 77 skip (no compiler or qemu at all), anything else fails.
set -uo pipefail
cd "$(dirname "$0")/../.."
. firmware_ctrl/arm/targets.sh
DUR=${PIL_DURATION:-2}
DARG=(--duration "$DUR"); [ "$DUR" = full ] && DARG=()
SCN=${PIL_SCENARIO:-tuned_heading_45}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/test_pil.XXXXXX")
QP=
trap '[ -n "$QP" ] && kill $QP 2>/dev/null; rm -rf "$WORK"' EXIT
make --no-print-directory -s build/bin/snake-run build/bin/snake-sim build/bin/snake-fwconfig || exit 1
build/bin/snake-run "scenarios/$SCN.json" "${DARG[@]}" --out "$WORK/run" --quiet || { echo "FAIL: snake-run"; exit 1; }
ran=0 failed=0
printf '%-14s %-28s %8s %8s %8s %6s %9s %s\n' target board min median max MHz "load %" identical
for t in ${PIL_TARGETS:-$mcu_targets}; do
  tool=$(mcu_tool "$t"); q=$(mcu_qemu "$t")
  if ! command -v "${tool}gcc" >/dev/null || ! command -v "${q%% *}" >/dev/null; then
    echo "skip: $t: ${tool}gcc or ${q%% *} not installed (scripts/deps.sh)"; continue
  fi
  ran=$((ran + 1))
  elf=build/mcu/$t/pil-$SCN.elf
  make --no-print-directory -s "$elf" > "$WORK/make-$t.txt" 2>&1 || { cat "$WORK/make-$t.txt"; echo "FAIL: $t: build"; failed=1; continue; }
  sock=$WORK/$t.sock shift=$(mcu_shift "$t")
  timeout 900 $q -nographic -monitor none -icount shift="$shift",sleep=off \
    -chardev socket,id=uart,path="$sock",server=on,wait=off -serial chardev:uart \
    -semihosting-config enable=on,target=native -kernel "$elf" 2> "$WORK/qemu-$t.txt" >/dev/null &
  QP=$!
  for i in $(seq 100); do [ -S "$sock" ] && break; sleep 0.1; done
  if ! build/bin/snake-sim --bus "slcan:$sock" --lockstep "scenarios/$SCN.json" "${DARG[@]}" \
      --out "$WORK/pil-$t" --quiet; then
    echo "FAIL: $t: snake-sim over slcan"; failed=1; kill $QP 2>/dev/null; wait $QP 2>/dev/null; QP=; continue
  fi
  wait $QP; qrc=$?; QP=
  rep=$(grep '^pil:' "$WORK/qemu-$t.txt" || true)
  if [ $qrc -ne 0 ] || [ -z "$rep" ]; then
    echo "FAIL: $t: the image did not report and exit 0 (qemu $qrc): $(head -3 "$WORK/qemu-$t.txt")"; failed=1; continue
  fi
  same=no
  cmp -s "$WORK/run/log.csv" "$WORK/pil-$t/log.csv" && same=yes
  /usr/bin/python3 - "$rep" "$shift" "$(mcu_mhz "$t")" "$t" "$(mcu_board "$t")" "$same" <<'PY'
import sys
kv = dict(x.split('=') for x in sys.argv[1].split()[1:])
shift, mhz = int(sys.argv[2]), float(sys.argv[3])
ns_tick = 1e9 / float(kv['tick_hz'])
ins = lambda ticks: (float(ticks) - float(kv['calib'])) * ns_tick / 2 ** shift
med = ins((float(kv['median_lo']) + float(kv['median_hi'])) / 2)
load = 100 * ins(kv['max']) / (mhz * 1e6 * 0.002)
print('%-14s %-28s %8.0f %8.0f %8.0f %6.0f %9.2f %s  (%s periods; median within +-%.1f %%)' % (
    sys.argv[4], sys.argv[5], ins(kv['min']), med, ins(kv['max']), mhz, load, sys.argv[6],
    kv['periods'], 100 * (float(kv['median_hi']) - float(kv['median_lo'])) / 2 / max(1, float(kv['median_lo']))))
PY
  if [ $same != yes ]; then
    echo "FAIL: $t: log.csv differs from snake-run's:"; cmp "$WORK/run/log.csv" "$WORK/pil-$t/log.csv"; failed=1
  fi
done
[ $ran -gt 0 ] || { echo "skip: no MCU compiler and qemu installed"; exit 77; }
[ $failed -eq 0 ] && echo "ok: PIL lockstep $SCN ${DUR} s: every target's log identical to snake-run's"
exit $failed
