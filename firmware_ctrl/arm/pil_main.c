/* pil_main.c: the controller's firmware for processor-in-the-loop runs: the reference
 * main loop of docs/porting.md on a real board's UART.
 *
 * The UART speaks slcan (pil_slcan.h) to the host, as a USB-CAN adapter does, so that
 * the host's --bus slcan:DEVICE (bus/src/sb_slcan.c) or slcand sees a CAN bus whose only
 * other node is this controller.  Each received frame goes through the wire codec into
 * the controller's port (sc_port); the plant's SYNC frame ends a period: the controller
 * steps once on the inputs of that period (t_us = step * period) and its frames (torques,
 * telemetry, rejected-frame counters, status with the step echo) go back over the UART.
 * Until the first SYNC, a status heartbeat every 100 ms tells the plant we listen.
 * The control path uses no semihosting; after the plant's end-of-run SYNC the image
 * reports what it measured (board ticks per sc_step) through semihosting and exits. */
#include "board.h"
#include "pil_config.h"
#include "pil_slcan.h"
#include "snakectl/sc_port.h"

static sc_ctrl sc_instance;
static sc_port port;
static pil_slcan link;

/* Ticks per sc_step: minimum, maximum, sum and a log-linear histogram (128 bins per
 * octave above 256 ticks, exact below) for the median. */
#define HIST_OCT 128u
#define HIST_BINS (256u + 17u * HIST_OCT)
static uint16_t hist[HIST_BINS];
static uint32_t t_min = 0xFFFFFFFFu, t_max, t_calib = 0xFFFFFFFFu;
static uint64_t t_sum;
static uint32_t periods;

static uint32_t bin_of(uint32_t x)
{
    if (x < 256u) return x;
    uint32_t e = 8u;
    while (e < 24u && (x >> (e + 1u)) != 0u) e++;
    uint32_t b = 256u + (e - 8u) * HIST_OCT + ((x >> (e - 7u)) & (HIST_OCT - 1u));
    return b < HIST_BINS ? b : HIST_BINS - 1u;
}

static uint32_t bin_low(uint32_t b)
{
    if (b < 256u) return b;
    uint32_t e = 8u + (b - 256u) / HIST_OCT, m = (b - 256u) % HIST_OCT;
    return (1u << e) + (m << (e - 7u));
}

static void send_frame(const sw_frame *f)
{
    char line[24];
    int n = pil_slcan_format(f, line);
    for (int i = 0; i < n; i++) board_uart_putc((uint8_t)line[i]);
}

static void send_str(const char *s)
{
    while (*s) board_uart_putc((uint8_t)*s++);
}

static uint32_t step;        /* plant step of the last SYNC, unwrapped (mod 2^32) */
static uint16_t last_raw;
static int have_step;

static void period(void)
{
    sc_input in;
    sc_output out;
    sw_frame f[SC_PORT_MAX_TX];
    sc_port_input(&port, &in);
    in.t_us = step * pil_period_us;
    const uint32_t t0 = board_ticks();
    sc_step(&sc_instance, &in, &out);
    const uint32_t dt = (board_ticks() - t0) & board_tick_mask;
    const int n = sc_port_output(&port, &out, &in, (uint16_t)step, true, f);
    for (int i = 0; i < n; i++) send_frame(&f[i]);
    if (dt < t_min) t_min = dt;
    if (dt > t_max) t_max = dt;
    t_sum += dt;
    const uint32_t b = bin_of(dt);
    if (hist[b] < 0xFFFFu) hist[b]++;
    periods++;
}

static char *put_dec(char *p, uint64_t v)
{
    char tmp[24];
    int n = 0;
    do { tmp[n++] = (char)('0' + (int)(v % 10u)); v /= 10u; } while (v);
    while (n) *p++ = tmp[--n];
    return p;
}

static char *put_s(char *p, const char *s)
{
    while (*s) *p++ = *s++;
    return p;
}

static void report(void)
{
    /* median: the bin holding the ((periods + 1) / 2)-th smallest */
    uint32_t want = (periods + 1u) / 2u, acc = 0u, b = 0u;
    for (; b < HIST_BINS; b++) {
        acc += hist[b];
        if (acc >= want) break;
    }
    char line[256], *p = line;
    p = put_s(p, "pil: board=");
    p = put_s(p, board_name);
    p = put_s(p, " periods=");
    p = put_dec(p, periods);
    p = put_s(p, " tick_hz=");
    p = put_dec(p, board_tick_hz);
    p = put_s(p, " calib=");
    p = put_dec(p, t_calib);
    p = put_s(p, " min=");
    p = put_dec(p, periods ? t_min : 0u);
    p = put_s(p, " median_lo=");
    p = put_dec(p, bin_low(b));
    p = put_s(p, " median_hi=");
    p = put_dec(p, b + 1u < HIST_BINS ? bin_low(b + 1u) : bin_low(b));
    p = put_s(p, " max=");
    p = put_dec(p, t_max);
    p = put_s(p, " sum=");
    p = put_dec(p, t_sum);
    p = put_s(p, "\n");
    *p = '\0';
    sc_semihost_write0(line);
}

int main(void)
{
    board_init();
    /* the cost of the measurement itself: two reads back to back */
    for (int i = 0; i < 8; i++) {
        const uint32_t a = board_ticks();
        const uint32_t d = (board_ticks() - a) & board_tick_mask;
        if (d < t_calib) t_calib = d;
    }
    if (sc_init(&sc_instance, &pil_config) != SC_OK) {
        sc_semihost_write0("pil: sc_init refused the compiled-in configuration\n");
        return 1;
    }
    sc_port_init(&port, pil_config.n_links, pil_rejects_every);
    pil_slcan_init(&link);
    const uint32_t hello = board_tick_hz / 10u;
    uint32_t last_hello = board_ticks();
    for (;;) {
        const int c = board_uart_getc();
        if (c >= 0) {
            sw_frame f;
            char reply[8];
            const bool was_open = link.open;
            const pil_slcan_event ev = pil_slcan_byte(&link, (uint8_t)c, &f, reply);
            if (ev != PIL_SLCAN_NONE) send_str(reply);
            if (link.open && !was_open) last_hello = (board_ticks() - hello) & board_tick_mask;
            if (ev == PIL_SLCAN_FRAME) {
                const bool ended = port.ended;
                if (sc_port_rx(&port, &f) == SW_OK && f.id == SW_ID_SYNC && port.ended == ended) {
                    const uint16_t raw = port.sync_step;
                    if (!have_step) step = raw;
                    else step += (uint16_t)(raw - last_raw);
                    last_raw = raw;
                    have_step = 1;
                    period();
                }
                if (port.ended) break;
            }
            continue;
        }
        /* idle: heartbeats until the plant's first SYNC */
        if (link.open && !have_step && ((board_ticks() - last_hello) & board_tick_mask) >= hello) {
            sw_frame f;
            sw_pack_status(&port.tx, &f, (uint8_t)SC_MODE_IDLE, 0, 0xFFFF);
            send_frame(&f);
            last_hello = board_ticks();
        }
        board_idle();
    }
    report();
    return 0;
}
