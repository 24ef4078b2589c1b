/* board_virt.c: qemu's RISC-V `virt` machine: NS16550A UART at 0x10000000, the CLINT's
 * 10 MHz mtime (low word) as the tick counter. */
#include "board.h"

#define UART 0x10000000u
#define UART_RBR (*(volatile uint8_t *)(UART + 0u))
#define UART_THR (*(volatile uint8_t *)(UART + 0u))
#define UART_FCR (*(volatile uint8_t *)(UART + 2u))
#define UART_LCR (*(volatile uint8_t *)(UART + 3u))
#define UART_LSR (*(volatile uint8_t *)(UART + 5u)) /* bit 0 data ready, bit 5 THR empty */
#define MTIME_LO (*(volatile uint32_t *)0x0200BFF8u)

const uint32_t board_tick_hz = 10000000u;
const uint32_t board_tick_mask = 0xFFFFFFFFu;
const char board_name[] = "virt";

void board_init(void)
{
    UART_LCR = 3u; /* 8N1 */
    UART_FCR = 1u; /* FIFOs on */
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
    /* busy poll (no sleep on this board yet) */
}
