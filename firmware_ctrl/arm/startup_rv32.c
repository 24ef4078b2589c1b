/* startup_rv32.c: reset code of the controller's RV32IMAC images (machine mode, one
 * hart, no interrupts).  Sets gp and sp, copies .data, zeroes .bss, runs main, then
 * reports the result through RISC-V semihosting (SYS_EXIT), which qemu and debug probes
 * understand. */
#include <stdint.h>

/* Linker-script symbols (rv32_virt.ld): only their addresses mean something. */
extern uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[];
int main(void);
void _start(void);
void rv_reset(void);
void sc_semihost_exit(int status);
void sc_semihost_write0(const char *s);

__attribute__((naked, section(".text.start"))) void _start(void)
{
    __asm__ volatile(".option push\n\t.option norelax\n\t"
                     "la gp, __global_pointer$\n\t.option pop\n\t"
                     "la sp, _estack\n\t"
                     "j rv_reset");
}

/* Semihosting call: a0 = operation, a1 = argument, the ebreak between the two marker
 * instructions (uncompressed, within one page: aligned to 16 bytes). */
static int semihost(int op, const void *arg)
{
    register int a0 __asm__("a0") = op;
    register const void *a1 __asm__("a1") = arg;
    __asm__ volatile(".option push\n\t.option norvc\n\t.balign 16\n\t"
                     "slli zero, zero, 0x1f\n\tebreak\n\tsrai zero, zero, 0x7\n\t.option pop"
                     : "+r"(a0) : "r"(a1) : "memory");
    return a0;
}

void sc_semihost_write0(const char *s)
{
    (void)semihost(0x04, s); /* SYS_WRITE0: a NUL-terminated string */
}

void sc_semihost_exit(int status)
{
    /* SYS_EXIT with ADP_Stopped_ApplicationExit (0) or RunTimeErrorUnknown (1). */
    (void)semihost(0x18, (const void *)(uintptr_t)(status == 0 ? 0x20026u : 0x20023u));
    for (;;) {
    }
}

void rv_reset(void)
{
    const uintptr_t n_data = ((uintptr_t)_edata - (uintptr_t)_sdata) / 4u;
    const uintptr_t n_bss = ((uintptr_t)_ebss - (uintptr_t)_sbss) / 4u;
    for (uintptr_t i = 0; i < n_data; i++) _sdata[i] = _sidata[i];
    for (uintptr_t i = 0; i < n_bss; i++) _sbss[i] = 0u;
    sc_semihost_exit(main());
}
