/* startup.c: reset and vector table of the controller's Cortex-M images (M0+, M3, M4F,
 * M7).  Enables the FPU when the code is built for one (__ARM_FP; an FPU-less core has
 * no CPACR to write), copies .data, zeroes .bss, runs main, then reports the result
 * through semihosting (SYS_EXIT), which qemu and debug probes understand; on a
 * board without a debugger the BKPT faults and the core parks in the handler. */
#include <stdint.h>

/* Linker-script symbols (cortex_m4f.ld, microbit.ld): only their addresses mean something. */
extern uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[], _estack[];
int main(void);
void Reset_Handler(void);
void Default_Handler(void);
void sc_semihost_exit(int status);
void sc_semihost_write0(const char *s);

void Wake_Handler(void);
void board_irq(void);

typedef void (*sc_vector)(void);

/* The 16 Cortex-M exceptions and the first 32 peripheral interrupts.  The test image
 * enables none; the PIL image's board may enable its UART receive interrupt to wake
 * from WFI (board_idle): it runs Wake_Handler, which lets the board clear its source
 * (board_irq). */
__attribute__((section(".isr_vector"), used))
const sc_vector sc_vectors[48] = {
    (sc_vector)(uintptr_t)_estack, /* initial stack pointer */
    Reset_Handler,
    Default_Handler, /* NMI          */
    Default_Handler, /* HardFault    */
    Default_Handler, /* MemManage    */
    Default_Handler, /* BusFault     */
    Default_Handler, /* UsageFault   */
    0, 0, 0, 0,
    Default_Handler, /* SVCall       */
    Default_Handler, /* DebugMonitor */
    0,
    Default_Handler, /* PendSV       */
    Wake_Handler,    /* SysTick      */
    Wake_Handler, Wake_Handler, Wake_Handler, Wake_Handler, Wake_Handler, Wake_Handler,
    Wake_Handler, Wake_Handler, Wake_Handler, Wake_Handler, Wake_Handler, Wake_Handler,
    Wake_Handler, Wake_Handler, Wake_Handler, Wake_Handler, Wake_Handler, Wake_Handler,
    Wake_Handler, Wake_Handler, Wake_Handler, Wake_Handler, Wake_Handler, Wake_Handler,
    Wake_Handler, Wake_Handler, Wake_Handler, Wake_Handler, Wake_Handler, Wake_Handler,
    Wake_Handler, Wake_Handler,
};

/* A board without interrupts to clear. */
__attribute__((weak)) void board_irq(void)
{
}

void Wake_Handler(void)
{
    board_irq();
}

void Default_Handler(void)
{
    for (;;) {
    }
}

/* Semihosting call: r0 = operation, r1 = argument, BKPT 0xAB (ARMv6-M and ARMv7-M). */
static int semihost(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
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

void Reset_Handler(void)
{
#if defined(__ARM_FP)
    /* FPU on first (CPACR: full access to CP10 and CP11): compiled code may use it. */
    volatile uint32_t *const cpacr = (volatile uint32_t *)0xE000ED88u;
    *cpacr |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
#endif

    /* Word counts from the addresses: the symbols are distinct objects to C. */
    const uintptr_t n_data = ((uintptr_t)_edata - (uintptr_t)_sdata) / 4u;
    const uintptr_t n_bss = ((uintptr_t)_ebss - (uintptr_t)_sbss) / 4u;
    for (uintptr_t i = 0; i < n_data; i++) _sdata[i] = _sidata[i];
    for (uintptr_t i = 0; i < n_bss; i++) _sbss[i] = 0u;

    sc_semihost_exit(main());
}
