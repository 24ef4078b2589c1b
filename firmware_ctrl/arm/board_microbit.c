/* board_microbit.c: nRF51822 (BBC micro:bit v1, Cortex-M0; qemu `microbit`): UART0 at
 * 0x40002000 (EasyDMA-less: RXD/TXD registers and their events), SysTick on the 16 MHz
 * processor clock. */
#include "board.h"

#define UART0 0x40002000u
#define REG(off) (*(volatile uint32_t *)(UART0 + (off)))
#define TASKS_STARTRX REG(0x000u)
#define TASKS_STARTTX REG(0x008u)
#define EVENTS_RXDRDY REG(0x108u)
#define EVENTS_TXDRDY REG(0x11Cu)
#define UART_INTENSET REG(0x304u)
#define UART_INTENCLR REG(0x308u)
#define UART_ENABLE REG(0x500u)
#define UART_RXD REG(0x518u)
#define UART_TXD REG(0x51Cu)
#define UART_BAUDRATE REG(0x524u)
#define NVIC_ISER0 (*(volatile uint32_t *)0xE000E100u)
#define UART0_IRQ 2u
#define RXDRDY_BIT (1u << 2)
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

const uint32_t board_tick_hz = 16000000u;
const uint32_t board_tick_mask = 0xFFFFFFu;
const char board_name[] = "microbit";

static int tx_busy;

void board_init(void)
{
    UART_BAUDRATE = 0x01D7E000u; /* 115200 baud */
    UART_ENABLE = 4u;
    TASKS_STARTRX = 1u;
    TASKS_STARTTX = 1u;
    NVIC_ISER0 = 1u << UART0_IRQ;
    __asm__ volatile("cpsie i" ::: "memory");
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0u;
    SYST_CSR = 7u; /* processor clock, interrupt (a wake-up every 2^24 ticks), on */
}

/* The UART's interrupt only wakes board_idle: it is switched off here (the event stays
 * for board_uart_getc) and back on by board_idle. */
void board_irq(void)
{
    UART_INTENCLR = RXDRDY_BIT;
}

int board_uart_getc(void)
{
    if (!EVENTS_RXDRDY) return -1;
    EVENTS_RXDRDY = 0u; /* clear first: the next byte sets it again */
    return (int)(UART_RXD & 0xFFu);
}

void board_uart_putc(uint8_t c)
{
    if (tx_busy) {
        while (!EVENTS_TXDRDY) {
        }
    }
    EVENTS_TXDRDY = 0u;
    UART_TXD = c;
    tx_busy = 1;
}

uint32_t board_ticks(void)
{
    return (0xFFFFFFu - SYST_CVR) & 0xFFFFFFu;
}

void board_idle(void)
{
    UART_INTENSET = RXDRDY_BIT;
    /* a byte landing between this test and WFI is picked up at the next wake-up */
    if (!EVENTS_RXDRDY) __asm__ volatile("wfi" ::: "memory");
}
