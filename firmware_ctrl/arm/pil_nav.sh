#!/usr/bin/env bash
# pil_nav.sh: the navigation mission with the controller in an emulated MCU.  snake-sim
# (the plant, on LCM loopback, ttl=0) and snake-nav (navigation, a host process) run as in
# tests/bus/test_lcm_nav.sh; the controller is the PIL firmware in qemu, its slcan UART
# joined to the LCM bus by snake-canbridge.  The plant's log.csv, navigation columns
# included, must equal snake-run's byte for byte.  Prints the firmware's instructions per
# sc_step as test_pil.sh does.
#   PIL_TARGET (default cortex-m4f), PIL_SCENARIO (default paper_nav_obstacle),
#   PIL_DURATION simulated seconds or "full" (default full)
set -uo pipefail
cd "$(dirname "$0")/../.."
. firmware_ctrl/arm/targets.sh
T=${PIL_TARGET:-cortex-m4f}
SCN=${PIL_SCENARIO:-paper_nav_obstacle}
DUR=${PIL_DURATION:-full}
DARG=(--duration "$DUR"); [ "$DUR" = full ] && DARG=()
PORT=$(( 20000 + ($$ % 20000) ))
BUS="lcm:udpm://239.255.76.67:${PORT}?ttl=0"
WORK=$(mktemp -d "${TMPDIR:-/tmp}/pil_nav.XXXXXX")
PIDS=()
trap 'for p in "${PIDS[@]}"; do kill $p 2>/dev/null; done; rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
make --no-print-directory -s build/bin/snake-run build/bin/snake-sim build/bin/snake-nav \
  build/bin/snake-canbridge "build/mcu/$T/pil-$SCN.elf" || fail "build"
build/bin/snake-run "scenarios/$SCN.json" "${DARG[@]}" --out "$WORK/run" --quiet || fail "snake-run"
sock=$WORK/uart.sock
$(mcu_qemu "$T") -nographic -monitor none -icount shift="$(mcu_shift "$T")",sleep=off \
  -chardev socket,id=uart,path="$sock",server=on,wait=off -serial chardev:uart \
  -semihosting-config enable=on,target=native -kernel "build/mcu/$T/pil-$SCN.elf" \
  2> "$WORK/qemu.txt" >/dev/null &
QP=$!; PIDS+=($QP)
for i in $(seq 100); do [ -S "$sock" ] && break; sleep 0.1; done
build/bin/snake-sim --bus "$BUS" --lockstep "scenarios/$SCN.json" "${DARG[@]}" --out "$WORK/pil" \
  --quiet --timeout 60 &
SP=$!; PIDS+=($SP)
build/bin/snake-nav --bus "$BUS" "scenarios/$SCN.json" --out "$WORK/nav" --quiet --timeout 60 &
NP=$!; PIDS+=($NP)
sleep 0.5
build/bin/snake-canbridge --bus "$BUS" --bus "slcan:$sock" --quiet &
BP=$!; PIDS+=($BP)
wait $SP || fail "snake-sim exited $?"
if [ "$DUR" = full ]; then
  wait $NP || fail "snake-nav exited $?"
else
  kill $NP 2>/dev/null; wait $NP 2>/dev/null # a shortened run: the mission is not over
fi
wait $BP || fail "snake-canbridge exited $?"
wait $QP || fail "qemu exited $?"
PIDS=()
rep=$(grep '^pil:' "$WORK/qemu.txt") || fail "no report from the firmware"
echo "$T: $rep"
cmp "$WORK/run/log.csv" "$WORK/pil/log.csv" || fail "$SCN: logs differ with the controller in $T"
echo "ok: $SCN ($DUR s) with the controller in $T (qemu $(mcu_board "$T")) and snake-nav: $(wc -l < "$WORK/pil/log.csv") lines, identical to snake-run's"
