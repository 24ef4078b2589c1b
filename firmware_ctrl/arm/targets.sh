# targets.sh: the MCU targets as the scripts see them (sourced; firmware_ctrl/arm/module.mk
# has their compiler flags).  mcu_targets: every target; mcu_tool T: its compiler prefix;
# mcu_qemu T: the qemu command that runs its images (machine, core); mcu_board T: the
# emulated board; mcu_shift T: the -icount shift for instruction counts (one instruction
# lasts 2^shift = 64 ns of virtual time: a tick of the board's counter, 40 ns on mps2,
# 62.5 ns on microbit, 100 ns on virt, resolves 1.6 instructions or better).
mcu_targets="cortex-m0plus cortex-m3 cortex-m4f cortex-m7 rv32imac"
mcu_tool() { case $1 in rv32imac) echo riscv64-unknown-elf- ;; *) echo arm-none-eabi- ;; esac; }
mcu_qemu() {
  case $1 in
    # qemu 7.2 has no Cortex-M0+ machine: the micro:bit's Cortex-M0 runs the same ARMv6-M code
    cortex-m0plus) echo "qemu-system-arm -M microbit" ;;
    cortex-m3)     echo "qemu-system-arm -M mps2-an385" ;;
    cortex-m4f)    echo "qemu-system-arm -M mps2-an386" ;;
    cortex-m7)     echo "qemu-system-arm -M mps2-an500" ;;
    rv32imac)      echo "qemu-system-riscv32 -M virt -bios none" ;;
  esac
}
mcu_board() {
  case $1 in
    cortex-m0plus) echo "microbit (nRF51, Cortex-M0)" ;;
    cortex-m3) echo "mps2-an385 (Cortex-M3)" ;;
    cortex-m4f) echo "mps2-an386 (Cortex-M4F)" ;;
    cortex-m7) echo "mps2-an500 (Cortex-M7)" ;;
    rv32imac) echo "virt (RV32)" ;;
  esac
}
mcu_shift() { echo 6; }
# The clock the load figures are quoted at, MHz.
mcu_mhz() {
  case $1 in cortex-m0plus) echo 48 ;; cortex-m3) echo 72 ;; cortex-m4f) echo 168 ;;
    cortex-m7) echo 480 ;; rv32imac) echo 100 ;; esac
}
