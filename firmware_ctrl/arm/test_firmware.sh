#!/usr/bin/env bash
# test_firmware.sh: `make firmware` and its checks, as a test (SCRIPT_TESTS).
#  1. the Cortex-M4F library and test image build, and check.sh passes (sizes within
#     target, no heap/printf/double symbols, stack of sc_step reported);
#  2. the symbol check does catch a bad object (a double multiply and a malloc);
#  3. the image runs on qemu-system-arm's mps2-an386 (Cortex-M4) and its output (torque
#     bit patterns and a checksum over every torque, gait bias and frequency of the 3500
#     periods of sequence.c: P laws, then PI laws on both loops with ramps, binding limits,
#     stop, restart and command timeout) equals the host build's for the same sequence.
# Exit 0 pass, 77 skip (no arm-none-eabi-gcc, or no qemu-system-arm: the comparison, this
# test's point, cannot run), anything else fails.
set -euo pipefail
cd "$(dirname "$0")/../.."
if ! command -v arm-none-eabi-gcc >/dev/null; then
  echo "skip: arm-none-eabi-gcc not installed (scripts/deps.sh)"; exit 77
fi
make --no-print-directory firmware

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/bad.c" <<'C'
#include <stdlib.h>
double twice(double x);
double twice(double x) { return 2.0 * x * (double)(size_t)malloc(4); }
C
arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -Os \
  -c "$tmp/bad.c" -o "$tmp/bad.o"
if firmware_ctrl/arm/check.sh --forbidden "$tmp/bad.o"; then
  echo "FAIL: the symbol check missed a double helper and malloc"; exit 1
fi
echo "symbol check catches a bad object: ok"

if ! command -v qemu-system-arm >/dev/null; then
  echo "skip: qemu-system-arm not installed: image not run (scripts/deps.sh installs it)"
  exit 77
fi
build/arm/seq-host > "$tmp/host.txt"
# every period of both phases reported: 2000/50 + 1500/50 lines and the checksum
want_lines=71
[ "$(wc -l < "$tmp/host.txt")" -eq $want_lines ] || { echo "FAIL: seq-host printed $(wc -l < "$tmp/host.txt") lines, want $want_lines"; exit 1; }
for m in 0 1 2; do
  grep -q " m=$m " "$tmp/host.txt" || { echo "FAIL: the sequence never reports mode $m"; exit 1; }
done
# semihosting SYS_WRITE0 output goes to qemu's stderr; SYS_EXIT gives its exit status
timeout 60 qemu-system-arm -M mps2-an386 -cpu cortex-m4 -nographic -monitor none \
  -serial none -semihosting-config enable=on,target=native \
  -kernel build/arm/snakectl-test.elf 2> "$tmp/mcu.txt" >/dev/null
lines=$(wc -l < "$tmp/host.txt")
if ! cmp -s "$tmp/host.txt" "$tmp/mcu.txt"; then
  echo "FAIL: Cortex-M4 (qemu) and host outputs differ:"; diff "$tmp/host.txt" "$tmp/mcu.txt" | head -20
  exit 1
fi
echo "qemu mps2-an386 run: $lines lines, bit-identical to the host build ($(tail -n 1 "$tmp/host.txt"))"
