/* board.h: what the controller's MCU images need of a board: a UART (polled, 8N1), a
 * free-running tick counter for measurements, and the semihosting exit of the test
 * images.  One board_<name>.c per board (docs/porting.md, "Adding a target"). */
#ifndef SC_BOARD_H
#define SC_BOARD_H

#include <stdint.h>

/* UART on, SysTick (or the board's timer) counting. */
void board_init(void);
/* One received byte (0..255), or -1 when none is waiting.  Never blocks. */
int board_uart_getc(void);
/* Sends one byte; waits while the transmitter is full. */
void board_uart_putc(uint8_t c);
/* Nothing to do this time round the main loop: sleeps until the UART has a byte (WFI,
 * woken by its receive interrupt) where the board file does so, else returns. */
void board_idle(void);
/* Clears the interrupt board_idle sleeps on (called from the wake-up handler). */
void board_irq(void);
/* Free-running tick counter: counts up, wraps at BOARD_TICK_MASK + 1. */
uint32_t board_ticks(void);
/* Its rate in Hz and its wrap mask (from the board file). */
extern const uint32_t board_tick_hz;
extern const uint32_t board_tick_mask;
/* The board's name as the reports print it. */
extern const char board_name[];

/* Semihosting (startup.c, startup_rv32.c): only to report after a run and to exit. */
void sc_semihost_write0(const char *s);
void sc_semihost_exit(int status);

#endif
