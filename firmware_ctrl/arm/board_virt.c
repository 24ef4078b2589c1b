/* board_virt.c: qemu's RISC-V `virt` machine: NS16550A UART at 0x10000000 (PLIC source
 * 10), the CLINT's 10 MHz mtime (low word) as the tick counter.  board_idle sleeps in WFI
 * with the machine external and timer interrupts enabled in mie but not globally
 * (mstatus.MIE = 0): WFI wakes on them, no handler runs. */
#include "board.h"

#define UART 0x10000000u
#define UART_RBR (*(volatile uint8_t *)(UART + 0u))
#define UART_THR (*(volatile uint8_t *)(UART + 0u))
#define UART_IER (*(volatile uint8_t *)(UART + 1u))
#define UART_FCR (*(volatile uint8_t *)(UART + 2u))
#define UART_LCR (*(volatile uint8_t *)(UART + 3u))
#define UART_LSR (*(volatile uint8_t *)(UART + 5u)) /* bit 0 data ready, bit 5 THR empty */
#define PLIC_PRIO10 (*(volatile uint32_t *)(0x0C000000u + 4u * 10u))
#define PLIC_ENABLE0 (*(volatile uint32_t *)0x0C002000u) /* hart 0, M mode */
#define PLIC_THRESHOLD0 (*(volatile uint32_t *)0x0C200000u)
#define PLIC_CLAIM0 (*(volatile uint32_t *)0x0C200004u)
#define MTIME_LO (*(volatile uint32_t *)0x0200BFF8u)
#define MTIME_HI (*(volatile uint32_t *)0x0200BFFCu)
#define MTIMECMP_LO (*(volatile uint32_t *)0x02004000u)
#define MTIMECMP_HI (*(volatile uint32_t *)0x02004004u)

const uint32_t board_tick_hz = 10000000u;
const uint32_t board_tick_mask = 0xFFFFFFFFu;
const char board_name[] = "virt";

void board_init(void)
{
    UART_LCR = 3u; /* 8N1 */
    UART_FCR = 1u; /* FIFOs on */
    UART_IER = 1u; /* received-data interrupt */
    PLIC_PRIO10 = 1u;
    PLIC_THRESHOLD0 = 0u;
    PLIC_ENABLE0 = 1u << 10;
    __asm__ volatile(".option push\n\t.option arch, +zicsr\n\tcsrc mstatus, %0\n\t"
                     "csrs mie, %1\n\t.option pop" ::"r"(8u), "r"((1u << 11) | (1u << 7)) : "memory");
}

int board_uart_getc(void)
{
    if (!(UART_LSR & 1u)) return -1;
    return (int)UART_RBR;
}

void board_uart_putc(uint8_t c)
{
    while (!(UART_LSR & 0x20u)) {
    }
    UART_THR = c;
}

uint32_t board_ticks(void)
{
    return MTIME_LO;
}

void board_idle(void)
{
    /* a timer wake-up 1 ms ahead too: WFI never waits longer than that for a byte */
    const uint32_t hi = MTIME_HI, lo = MTIME_LO + 10000u;
    MTIMECMP_HI = 0xFFFFFFFFu;
    MTIMECMP_LO = lo;
    MTIMECMP_HI = hi + (lo < 10000u ? 1u : 0u);
    if (!(UART_LSR & 1u)) __asm__ volatile("wfi" ::: "memory");
    PLIC_CLAIM0 = PLIC_CLAIM0; /* claim and complete: the UART asserts again while data waits */
}

void board_irq(void)
{
}
