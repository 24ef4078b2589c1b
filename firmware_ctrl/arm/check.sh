#!/usr/bin/env bash
# check.sh LIB WIRE_LIB ELF OBJDIR: the checks behind `make firmware TARGET=...`
# (docs/firmware.md), for the target named by MCU_TARGET, with the tools of MCU_TOOL
# (arm-none-eabi-, riscv64-unknown-elf-) and the SC_MAX_LINKS of MCU_MAX_LINKS that the
# library and image were built with:
#  - prints .text/.data/.bss of the controller library and of the wire codec (each
#    object, total), of the linked test image, and the libraries' share of the image
#    (from the link map);
#  - sizeof(sc_ctrl): the size of the image's sc_instance symbol (nm -S);
#  - worst-case stack of sc_step: frames summed along its call tree (stack.py), compiler
#    helpers' frames from the image's disassembly;
#  - fails if the library's undefined symbols or the image's symbols include heap,
#    printf-family or double-precision helpers, if the library has a double-precision
#    FPU instruction (.f64), or if a target is exceeded: controller + codec .text within
#    the budget below, instance <= 512 bytes.
#  check.sh --f64 FILE...: only the .f64 instruction check.
#  check.sh --forbidden FILE...: only the symbol check, on any objects/archives/images
#  (used by test_firmware.sh to show that the check catches a bad object).
set -euo pipefail
TOOL=${MCU_TOOL:-arm-none-eabi-}
NM=${TOOL}nm
# Forbidden: heap, stdio printing, soft-float double arithmetic and conversions (ARM EABI
# __aeabi_d*, __aeabi_*2d; libgcc __adddf3, __fixdfsi, __floatsidf, __extendsfdf2, ...).
bad='^(malloc|calloc|realloc|free|_(malloc|calloc|realloc|free)_r|v?(f|s|sn|as|d)?printf|_v?(f|s|sn|as|d)?printf_r|puts|fputs|putchar|__aeabi_d[a-z0-9_]*|__aeabi_[a-z0-9]*2d|__[a-z]+df[0-9a-z]*|__extendsfdf2|__truncdfsf2)$'
if [ "${1:-}" = "--forbidden" ]; then
  shift
  found=$($NM "$@" 2>/dev/null | awk 'NF {print $NF}' | grep -E "$bad" | sort -u || true)
  if [ -n "$found" ]; then echo "forbidden symbols: $(echo $found)"; exit 1; fi
  echo "forbidden symbols: none"; exit 0
fi
if [ "${1:-}" = "--f64" ]; then
  shift
  n=$(${TOOL}objdump -d --no-show-raw-insn "$@" | grep -cE '\.f64' || true)
  echo "double-precision FPU instructions (.f64): $n"
  [ "$n" -eq 0 ]; exit
fi
lib=$1 wire=$2 elf=$3 objdir=$4
target=${MCU_TARGET:-?}
links=${MCU_MAX_LINKS:?MCU_MAX_LINKS: the SC_MAX_LINKS the library was built with}
map=${elf%.elf}.map
here=$(dirname "$0")
SIZE=${TOOL}size
OBJDUMP=${TOOL}objdump
# Code budgets: 8.25 KiB on Thumb with an FPU (8 KiB until the supervision's fault handling
# and sc_init's layout check: 8216 bytes on the M4F), 9 KiB on soft-float Thumb (M0+, M3:
# the float operations are calls), 12 KiB on RV32IMAC (its code is less dense).
case $TOOL in riscv*) TEXT_MAX=12544 ;; *) TEXT_MAX=8448 ;; esac
case ${MCU_TARGET:-} in cortex-m0plus|cortex-m3) TEXT_MAX=9216 ;; esac
INST_MAX=512
status=0

echo "== target $target, SC_MAX_LINKS=$links"
echo "== controller library $lib and wire codec $wire (${TOOL}size, bytes)"
$SIZE -t "$lib" "$wire" | grep -v '(TOTALS)' | sed 's/ (ex [^)]*)//'
read -r ctl_text _ < <($SIZE -t "$lib" | tail -n 1)
read -r wire_text _ < <($SIZE -t "$wire" | tail -n 1)
lib_text=$((ctl_text + wire_text))
echo "controller $ctl_text + codec $wire_text = $lib_text bytes of .text"

echo "== test image $elf"
$SIZE "$elf"
# Library members' input sections kept in the image after --gc-sections, from the map.
read -r used_text used_data used_bss < <("$here/mapsize.py" "$map" "$lib")
echo "controller library in the image (after --gc-sections): text $used_text, data $used_data, bss $used_bss"
read -r used_text used_data used_bss < <("$here/mapsize.py" "$map" "$wire")
echo "wire codec in the image (after --gc-sections): text $used_text, data $used_data, bss $used_bss"

inst_hex=$($NM -S "$elf" | awk '$4 == "sc_instance" { print $2 }')
inst=$(( 16#${inst_hex:-0} ))
echo "sizeof(sc_ctrl) for SC_MAX_LINKS=$links: $inst bytes (sc_instance, nm -S)"

"$here/stack.py" --image "$elf" --objdump "$OBJDUMP" sc_step "$objdir/firmware_ctrl" "$objdir/wire" || status=1

# The library's external references: undefined in some member, defined in none.
lib_undef=$(comm -23 <($NM -u "$lib" "$wire" | awk 'NF && $NF !~ /:$/ {print $NF}' | sort -u) \
                     <($NM -g --defined-only "$lib" "$wire" | awk 'NF == 3 {print $3}' | sort -u))
lib_bad=$(echo "$lib_undef" | grep -E "$bad" || true)
elf_bad=$($NM "$elf" | awk '{print $NF}' | grep -E "$bad" | sort -u || true)
echo "external references of the library: $(echo $lib_undef)"
if [ -n "$lib_bad$elf_bad" ]; then
  echo "FAIL: forbidden symbols: library: ${lib_bad:-none}; image: ${elf_bad:-none}" | tr '\n' ' '; echo
  status=1
else
  echo "forbidden symbols (heap, printf family, double helpers): none in the library or the image"
fi
# Double-precision FPU instructions (an M7's FPU has them: the library must not use them).
f64=$($OBJDUMP -d --no-show-raw-insn "$lib" "$wire" | grep -cE '\.f64' || true)
if [ "$f64" -gt 0 ]; then
  echo "FAIL: $f64 double-precision FPU instructions (.f64) in the library:"
  $OBJDUMP -d --no-show-raw-insn "$lib" "$wire" | grep -E '\.f64' | head -5
  status=1
else
  echo "double-precision FPU instructions (.f64) in the library: none"
fi

if [ "$lib_text" -gt "$TEXT_MAX" ]; then echo "FAIL: controller + codec .text $lib_text > $TEXT_MAX"; status=1
else echo "controller + codec .text $lib_text <= $TEXT_MAX: ok"; fi
if [ -z "$inst_hex" ] || [ "$inst" -gt "$INST_MAX" ]; then echo "FAIL: instance ${inst:-?} > $INST_MAX"; status=1
else echo "instance $inst <= $INST_MAX: ok"; fi
[ $status -eq 0 ] && echo "firmware checks ($target): passed" || echo "firmware checks ($target): FAILED"
exit $status
