/* snake-canbridge: one CAN bus joined to another, frame for frame, both ways.
 *
 *   snake-canbridge --bus SPEC_A --bus SPEC_B [--timeout S] [--quiet]
 *
 * Every frame received on one bus is sent on the other (bus/ backends: lcm[:URL],
 * can:IFACE, slcan:DEVICE); LCM batches are published when the other side has nothing
 * more waiting.  Used to put a controller that speaks slcan (the PIL firmware in qemu, a
 * real adapter) on the LCM bus of snake-sim and snake-nav.  Ends when a plant's
 * end-of-run SYNC has crossed and a side closes, or when both are silent for --timeout
 * seconds (default 30).  Exit 0 after an end-of-run SYNC, 1 on a bus error or timeout, 2
 * bad arguments, 130 on a signal.
 */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snakebus/sb_bus.h"
#include "snakebus/sb_rt.h"
#include "cli.h"

#include <getopt.h>

static volatile sig_atomic_t stop_requested;
static void on_signal(int sig) { (void)sig; stop_requested = 1; }

static int usage(FILE *f, int rc)
{
    fputs("Usage: snake-canbridge --bus SPEC_A --bus SPEC_B [--timeout S] [--quiet]\n"
          "Joins two CAN buses (lcm[:URL], can:IFACE, slcan:DEVICE) frame for frame.\n"
          "  -b, --bus SPEC       a bus to join (twice)\n"
          "      --timeout S      give up after S s without a frame (default 30)\n"
          CLI_COMMON_USAGE, f);
    return rc;
}

/* Drains a into b.  Returns frames moved, or -1 on error; *end set by an END SYNC. */
static long pump(sb_bus *a, sb_bus *b, int64_t wait_us, int *end)
{
    long n = 0;
    sw_frame f;
    int r;
    while ((r = sb_recv(a, &f, n == 0 ? wait_us : 0)) == 1) {
        if (f.id == SW_ID_SYNC && f.dlc >= 2 && ((f.data[1] >> 4) & SW_SYNC_FLAG_END)) *end = 1; /* flags: wire/ */
        if (sb_send(b, &f)) {
            fprintf(stderr, "snake-canbridge: %s\n", sb_error(b));
            return -1;
        }
        n++;
    }
    if (r < 0) {
        if (!*end) fprintf(stderr, "snake-canbridge: %s\n", sb_error(a)); /* else: run over */
        return -1;
    }
    if (n && sb_flush(b)) {
        fprintf(stderr, "snake-canbridge: %s\n", sb_error(b));
        return -1;
    }
    return n;
}

int main(int argc, char **argv)
{
    const char *spec[2] = { NULL, NULL };
    int nspec = 0, quiet = 0, c;
    double timeout = 30.0;
    static const struct option opts[] = {
        { "bus", required_argument, NULL, 'b' }, { "timeout", required_argument, NULL, 't' },
        CLI_COMMON_OPTIONS, { NULL, 0, NULL, 0 },
    };
    cli_init("snake-canbridge");
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":b:t:" CLI_SHORT, opts, NULL)) != -1) {
        switch (c) {
        case 'b':
            if (nspec == 2) return cli_error("--bus: give it twice, not more");
            spec[nspec++] = optarg;
            break;
        case 't':
            if (cli_seconds("--timeout", optarg, 1e6, &timeout)) return CLI_EXIT_USAGE;
            break;
        case 'q': quiet = 1; break;
        case 'h': return usage(stdout, 0);
        case CLI_OPT_VERSION: return cli_print_version();
        default: return cli_getopt_error(c, argv, opts);
        }
    }
    if (optind < argc) return cli_error("unexpected argument '%s'", argv[optind]);
    if (nspec != 2) return cli_error("give --bus twice (the two buses to join)");
    char err[512];
    for (int k = 0; k < 2; k++)
        if (sb_check_spec(spec[k], err, sizeof err)) {
            fprintf(stderr, "snake-canbridge: %s\n", err);
            return 2;
        }
    sb_bus *bus[2];
    for (int k = 0; k < 2; k++) {
        bus[k] = sb_open(spec[k], err, sizeof err);
        if (!bus[k]) {
            fprintf(stderr, "snake-canbridge: %s\n", err);
            if (k) sb_close(bus[0]);
            return 1;
        }
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    int end = 0, rc = 0;
    long moved[2] = { 0, 0 };
    int64_t last = sb_now_ns();
    while (!stop_requested) {
        long a = pump(bus[0], bus[1], 1000, &end);
        long b = a < 0 ? -1 : pump(bus[1], bus[0], 0, &end);
        if (a < 0 || b < 0) { rc = end ? 0 : 1; break; }
        moved[0] += a;
        moved[1] += b;
        if (a || b) last = sb_now_ns();
        else if ((double)(sb_now_ns() - last) * 1e-9 > timeout) {
            fprintf(stderr, "snake-canbridge: both buses silent for %g s\n", timeout);
            rc = end ? 0 : 1;
            break;
        }
    }
    if (stop_requested) rc = 130;
    if (!quiet)
        printf("snake-canbridge: %ld frames %s -> %s, %ld frames back%s\n", moved[0], spec[0],
               spec[1], moved[1], end ? ", end of run seen" : "");
    sb_close(bus[0]);
    sb_close(bus[1]);
    return rc;
}
