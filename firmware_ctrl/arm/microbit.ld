/* microbit.ld: memory layout of the Cortex-M0/M0+ images on an nRF51822-class part (the
 * BBC micro:bit v1 that qemu's `microbit` machine models): 256 KiB flash at 0x00000000,
 * 16 KiB SRAM at 0x20000000. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 16K
}
_min_stack = 2K;                       /* the link fails if .data + .bss leave less */
INCLUDE cortex_m_sections.ld
