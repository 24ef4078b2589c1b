/* board_mps2.c: ARM MPS2 FPGA images (AN385 Cortex-M3, AN386 Cortex-M4, AN500 Cortex-M7;
 * qemu mps2-an385/-an386/-an500): CMSDK APB UART0 at 0x40004000, SysTick on the 25 MHz
 * processor clock. */
#include "board.h"

#define UART0 0x40004000u
#define UART_DATA (*(volatile uint32_t *)(UART0 + 0x00u))
#define UART_STATE (*(volatile uint32_t *)(UART0 + 0x04u)) /* bit 0 TX full, bit 1 RX full */
#define UART_CTRL (*(volatile uint32_t *)(UART0 + 0x08u))  /* bit 0 TX on, bit 1 RX on */
#define UART_BAUDDIV (*(volatile uint32_t *)(UART0 + 0x10u))
#define UART_INTCLEAR (*(volatile uint32_t *)(UART0 + 0x0Cu))
#define NVIC_ISER0 (*(volatile uint32_t *)0xE000E100u)
#define UART0_RX_IRQ 0u
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

const uint32_t board_tick_hz = 25000000u;
const uint32_t board_tick_mask = 0xFFFFFFu;
const char board_name[] = "mps2";

void board_init(void)
{
    UART_BAUDDIV = 25000000u / 115200u;
    UART_CTRL = 3u | 8u; /* TX, RX, RX interrupt (wakes board_idle) */
    NVIC_ISER0 = 1u << UART0_RX_IRQ;
    __asm__ volatile("cpsie i" ::: "memory");
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0u;
    SYST_CSR = 7u; /* processor clock, interrupt (a wake-up every 2^24 ticks), on */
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

/* The UART's receive interrupt (set until cleared): it only wakes board_idle. */
void board_irq(void)
{
    UART_INTCLEAR = 2u;
}

void board_idle(void)
{
    /* a byte landing between this test and WFI is picked up at the next wake-up */
    if (!(UART_STATE & 2u)) __asm__ volatile("wfi" ::: "memory");
}
