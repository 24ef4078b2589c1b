/* board_mps2.c: ARM MPS2 FPGA images (AN385 Cortex-M3, AN386 Cortex-M4, AN500 Cortex-M7;
 * qemu mps2-an385/-an386/-an500): CMSDK APB UART0 at 0x40004000, SysTick on the 25 MHz
 * processor clock. */
#include "board.h"

#define UART0 0x40004000u
#define UART_DATA (*(volatile uint32_t *)(UART0 + 0x00u))
#define UART_STATE (*(volatile uint32_t *)(UART0 + 0x04u)) /* bit 0 TX full, bit 1 RX full */
#define UART_CTRL (*(volatile uint32_t *)(UART0 + 0x08u))  /* bit 0 TX on, bit 1 RX on */
#define UART_BAUDDIV (*(volatile uint32_t *)(UART0 + 0x10u))
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

const uint32_t board_tick_hz = 25000000u;
const uint32_t board_tick_mask = 0xFFFFFFu;
const char board_name[] = "mps2";

void board_init(void)
{
    UART_BAUDDIV = 25000000u / 115200u;
    UART_CTRL = 3u;
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0u;
    SYST_CSR = 5u; /* processor clock, no interrupt, on */
}

int board_uart_getc(void)
{
    if (!(UART_STATE & 2u)) return -1;
    return (int)(UART_DATA & 0xFFu);
}

void board_uart_putc(uint8_t c)
{
    while (UART_STATE & 1u) {
    }
    UART_DATA = c;
}

uint32_t board_ticks(void)
{
    return (0xFFFFFFu - SYST_CVR) & 0xFFFFFFu; /* SysTick counts down */
}

void board_idle(void)
{
    /* busy poll */
}
