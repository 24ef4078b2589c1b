/* rv32_virt.ld: memory layout of the RV32IMAC images on qemu's `virt` machine (RAM from
 * 0x80000000, where the reset vector jumps with -bios none): a 256 KiB "flash" region for
 * code and constants, then 64 KiB of RAM; the same split as the Cortex-M images. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x80000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x80040000, LENGTH = 64K
}

ENTRY(_start)
_estack = ORIGIN(RAM) + LENGTH(RAM);   /* full-descending stack from the top */
_min_stack = 4K;                       /* the link fails if .data + .bss leave less */

SECTIONS
{
  .text : {
    KEEP(*(.text.start))
    *(.text .text.*)
    *(.rodata .rodata.* .srodata .srodata.*)
    . = ALIGN(4);
  } > FLASH

  _sidata = LOADADDR(.data);
  .data : {
    . = ALIGN(4);
    _sdata = .;
    __global_pointer$ = . + 0x800;
    *(.sdata .sdata.* .data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > FLASH

  .bss (NOLOAD) : {
    . = ALIGN(4);
    _sbss = .;
    *(.sbss .sbss.* .bss .bss.* COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM

  ASSERT(_ebss + _min_stack <= _estack, "RAM: no room left for the stack")
}
