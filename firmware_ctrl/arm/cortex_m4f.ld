/* cortex_m4f.ld: memory layout of the controller's test image on a generic
 * Cortex-M4F: 256 KiB flash at 0x00000000, 64 KiB SRAM at 0x20000000 (fits e.g. an
 * STM32F4-class part; qemu's mps2-an385, -an386 and -an500 have RAM at both
 * addresses). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}

_min_stack = 4K;                       /* the link fails if .data + .bss leave less */
INCLUDE cortex_m_sections.ld
