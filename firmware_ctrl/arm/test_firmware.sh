#!/usr/bin/env bash
# test_firmware.sh: `make firmware TARGET=...` and its checks, as a test (SCRIPT_TESTS),
# for every target of firmware_ctrl/arm/targets.sh:
#  1. the library and test image build, and check.sh passes (sizes within target, no
#     heap/printf/double symbols, no .f64 instruction, stack of sc_step bounded);
#  2. the symbol check does catch a bad object (a double multiply and a malloc), and the
#     .f64 check a double multiply built for the M7's double-precision FPU;
#  3. when the target's qemu is installed: the image runs on its board and its output
#     (torque bit patterns and a checksum over every torque, gait bias and frequency of the
#     3500 periods of sequence.c: P laws, then PI laws on both loops with ramps, binding
#     limits, stop, restart and command timeout) equals the host build's.
# A target whose compiler or qemu is missing is skipped with a line saying so.  Exit 0
# pass, 77 skip (no compiler, or no image could run: the comparison, this test's point,
# did not happen), anything else fails.
set -euo pipefail
cd "$(dirname "$0")/../.."
. firmware_ctrl/arm/targets.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
make --no-print-directory -s build/mcu/seq-host
build/mcu/seq-host > "$tmp/host.txt"
# every period of both phases reported: 2000/50 + 1500/50 lines and the checksum
want_lines=71
[ "$(wc -l < "$tmp/host.txt")" -eq $want_lines ] || { echo "FAIL: seq-host printed $(wc -l < "$tmp/host.txt") lines, want $want_lines"; exit 1; }
for m in 0 1 2; do
  grep -q " m=$m " "$tmp/host.txt" || { echo "FAIL: the sequence never reports mode $m"; exit 1; }
done
ran=0 failed=0 compared=0
for t in $mcu_targets; do
  tool=$(mcu_tool "$t")
  if ! command -v "${tool}gcc" >/dev/null; then
    echo "skip: $t: ${tool}gcc not installed (scripts/deps.sh)"; continue
  fi
  ran=$((ran + 1))
  if ! make --no-print-directory -s firmware TARGET="$t" > "$tmp/check-$t.txt" 2>&1; then
    cat "$tmp/check-$t.txt"; echo "FAIL: $t: make firmware"; failed=1; continue
  fi
  grep -E 'worst-case stack|sizeof|<=|passed' "$tmp/check-$t.txt" | sed "s/^/$t: /"
  q=$(mcu_qemu "$t")
  if ! command -v "${q%% *}" >/dev/null; then
    echo "$t: ${q%% *} not installed: image not run (scripts/deps.sh installs it)"; continue
  fi
  # semihosting SYS_WRITE0 output goes to qemu's stderr; SYS_EXIT gives its exit status
  if ! timeout 120 $q -nographic -monitor none -serial none \
      -semihosting-config enable=on,target=native -kernel "build/mcu/$t/snakectl-test.elf" \
      2> "$tmp/mcu-$t.txt" >/dev/null; then
    echo "FAIL: $t: the image did not exit 0 on $(mcu_board "$t")"; failed=1; continue
  fi
  if ! cmp -s "$tmp/host.txt" "$tmp/mcu-$t.txt"; then
    echo "FAIL: $t ($(mcu_board "$t")) and host outputs differ:"
    diff "$tmp/host.txt" "$tmp/mcu-$t.txt" | head -20; failed=1; continue
  fi
  compared=$((compared + 1))
  echo "$t: qemu $(mcu_board "$t"): $(wc -l < "$tmp/host.txt") lines, bit-identical to the host build ($(tail -n 1 "$tmp/host.txt"))"
done
[ $ran -gt 0 ] || { echo "skip: no MCU compiler installed (scripts/deps.sh)"; exit 77; }

cat > "$tmp/bad.c" <<'C'
#include <stdlib.h>
double twice(double x);
double twice(double x) { return 2.0 * x * (double)(size_t)malloc(4); }
C
if command -v arm-none-eabi-gcc >/dev/null; then
  arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -Os \
    -c "$tmp/bad.c" -o "$tmp/bad.o"
  if firmware_ctrl/arm/check.sh --forbidden "$tmp/bad.o"; then
    echo "FAIL: the symbol check missed a double helper and malloc"; exit 1
  fi
  echo "symbol check catches a bad object: ok"
  arm-none-eabi-gcc -mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard -Os \
    -c "$tmp/bad.c" -o "$tmp/bad7.o"
  if firmware_ctrl/arm/check.sh --f64 "$tmp/bad7.o"; then
    echo "FAIL: the .f64 check missed a double multiply on the M7's FPU"; exit 1
  fi
  echo ".f64 check catches a double-precision FPU instruction: ok"
fi
if command -v riscv64-unknown-elf-gcc >/dev/null; then
  riscv64-unknown-elf-gcc -march=rv32imac -mabi=ilp32 --specs=picolibc.specs -Os \
    -c "$tmp/bad.c" -o "$tmp/badrv.o"
  if MCU_TOOL=riscv64-unknown-elf- firmware_ctrl/arm/check.sh --forbidden "$tmp/badrv.o"; then
    echo "FAIL: the symbol check missed __muldf3 and malloc on RV32"; exit 1
  fi
  echo "symbol check catches a bad RV32 object: ok"
fi
[ $failed -eq 0 ] || exit 1
[ $compared -gt 0 ] || { echo "skip: no target's qemu installed: no image run (scripts/deps.sh)"; exit 77; }
