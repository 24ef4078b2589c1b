/* snake-busload: frames per second and worst-case CAN bus load of the protocol
 * (docs/wire.md) for a control rate, a link count and a bit rate.
 *
 * The computation is sw_busload() (wire/, snakewire/sw_busload.h), the same one the
 * programs that put a configuration on a bus check. */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "snakewire/sw_busload.h"
#include "snakewire/sw_wire.h"

#define LOAD_LIMIT SW_BUSLOAD_LIMIT

static void usage(FILE *out)
{
    fprintf(out,
            "Usage: snake-busload [--rate HZ] [--links N] [--bitrate BPS] [--nav-hz HZ]\n"
            "                     [--fd [--data-bitrate BPS]] [--telemetry] [--json] [--quiet]\n"
            "       snake-busload --table\n"
            "Frames per second per frame type and worst-case bus load (bit stuffing)\n"
            "of the snake robot's CAN protocol.\n"
            "  --rate HZ       control rate (default 500, i.e. a 2 ms period)\n"
            "  --links N       links of the robot, joints N-1 (default 6)\n"
            "  --bitrate BPS   CAN bit rate, with --fd the arbitration rate (default 1000000)\n"
            "  --fd            the CAN FD layout: packed joint and torque frames, bit-rate switch\n"
            "  --data-bitrate BPS  CAN FD data-phase bit rate (default 5000000)\n"
            "  --table         classic against CAN FD for 6, 10, 16, 24, 32 links at 500 Hz\n"
            "                  and 1 kHz (the other options' bit rates and command rate)\n"
            "  --nav-hz HZ     navigation command rate on the bus (default 10; 0: none)\n"
            "  --telemetry     include the controller's lockstep telemetry frames\n"
            "  --json          one JSON object instead of the table\n"
            "  -q, --quiet     print nothing: the exit status tells\n"
            "  -h, --help      this text\n"
            "  --version       print the program's name and version\n"
            "Exit status 0 when the load is within 70 %%, 1 when above, 2 on bad arguments.\n"
            "Examples:\n"
            "  snake-busload\n"
            "  snake-busload --rate 1000 --links 12 --bitrate 500000\n");
}

/* A number in [lo, hi] for option --opt; exits 2 with the one-line error. */
static double num(const char *opt, const char *s, double lo, double hi)
{
    char flag[32];
    double v;
    snprintf(flag, sizeof flag, "--%s", opt);
    if (cli_number(flag, s, lo, hi, &v)) exit(CLI_EXIT_USAGE);
    return v;
}

/* Classic against CAN FD, worst-case load per link count and rate. */
static int table(double bitrate, double data_bitrate, double nav_hz)
{
    static const int links[] = { 6, 10, 16, 24, 32 };
    static const double rates[] = { 500, 1000 };
    printf("worst-case bus load, %% (limit %.0f %%): classic CAN at %g bit/s, CAN FD at %g/%g "
           "bit/s (arbitration/data); commands at %g Hz\n", 100 * LOAD_LIMIT, bitrate, bitrate,
           data_bitrate, nav_hz);
    printf("%5s %8s %12s %10s %12s %10s\n", "links", "rate Hz", "classic fr/s", "classic %",
           "CAN FD fr/s", "CAN FD %");
    int all_fd_fit = 1;
    for (size_t r = 0; r < sizeof rates / sizeof rates[0]; r++)
        for (size_t i = 0; i < sizeof links / sizeof links[0]; i++) {
            sw_busload_cfg c = { rates[r], links[i], bitrate, nav_hz, 0, 0, data_bitrate };
            sw_busload_report a, b;
            sw_busload(&c, &a);
            c.fd = 1;
            sw_busload(&c, &b);
            printf("%5d %8g %12.0f %9.1f%s %12.0f %9.1f%s\n", links[i], rates[r], a.frames_per_s,
                   100 * a.load, a.load <= LOAD_LIMIT ? " " : "*", b.frames_per_s, 100 * b.load,
                   b.load <= LOAD_LIMIT ? " " : "*");
            if (b.load > LOAD_LIMIT) all_fd_fit = 0;
        }
    printf("* over the limit\n");
    return all_fd_fit ? 0 : 1;
}

int main(int argc, char **argv)
{
    double rate = 500, bitrate = 1e6, nav_hz = 10, data_bitrate = SW_BUSLOAD_FD_DATA_BITRATE;
    int links = 6, telemetry = 0, json = 0, fd = 0, want_table = 0;
    static const struct option opts[] = {
        { "rate", required_argument, 0, 'r' },   { "links", required_argument, 0, 'n' },
        { "bitrate", required_argument, 0, 'b' }, { "nav-hz", required_argument, 0, 'v' },
        { "telemetry", no_argument, 0, 't' },     { "json", no_argument, 0, 'j' },
        { "fd", no_argument, 0, 'f' },            { "data-bitrate", required_argument, 0, 'd' },
        { "table", no_argument, 0, 'T' },         CLI_COMMON_OPTIONS,                        { 0, 0, 0, 0 }
    };
    int c, quiet = 0;
    long links_l;
    cli_init("snake-busload");
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":" CLI_SHORT, opts, NULL)) != -1) {
        switch (c) {
        case 'r': rate = num("rate", optarg, 1, 1e5); break;
        case 'n':
            if (cli_int("--links", optarg, 2, SW_MAX_JOINTS + 1, &links_l)) return CLI_EXIT_USAGE;
            links = (int)links_l;
            break;
        case 'b': bitrate = num("bitrate", optarg, 1e3, 1e6); break;
        case 'v': nav_hz = num("nav-hz", optarg, 0, 1e4); break;
        case 't': telemetry = 1; break;
        case 'f': fd = 1; break;
        case 'd': data_bitrate = num("data-bitrate", optarg, 1e5, 1.6e7); break;
        case 'T': want_table = 1; break;
        case 'j': json = 1; break;
        case 'q': quiet = 1; break;
        case 'h': usage(stdout); return 0;
        case CLI_OPT_VERSION: return cli_print_version();
        default: return cli_getopt_error(c, argv, opts);
        }
    }
    if (optind != argc) return cli_error("unexpected argument '%s'", argv[optind]);
    if (want_table) return table(bitrate, data_bitrate, nav_hz);
    int nj = links - 1;
    sw_busload_cfg cfg = { rate, links, bitrate, nav_hz, telemetry, fd, data_bitrate };
    sw_busload_report rep;
    if (sw_busload(&cfg, &rep)) {
        fprintf(stderr, "snake-busload: configuration out of range\n");
        return 2;
    }
    const sw_busload_row *rows = rep.rows;
    int nr = rep.n_rows;
    double total_fps = rep.frames_per_s, total_bps = rep.bits_per_s, load = rep.load;
    if (quiet) {
        /* the exit status only */
    } else if (json) {
        printf("{\"rate\": %g, \"links\": %d, \"bitrate\": %g, ", rate, links, bitrate);
        if (fd) printf("\"layout\": \"fd\", \"data_bitrate\": %g, ", data_bitrate);
        printf("\"frames\": [");
        for (int i = 0; i < nr; i++) {
            printf("%s{\"name\": \"%s\", \"id\": %u, \"ids\": %d, \"dlc\": %d, \"frames_per_s\": %.6g, "
                   "\"worst_bits\": %d",
                   i ? ", " : "", rows[i].name, rows[i].id, rows[i].ids, rows[i].dlc,
                   rows[i].hz * rows[i].ids, rows[i].worst_bits);
            if (fd) printf(", \"arb_bits\": %d, \"worst_us\": %.6g", rows[i].arb_bits, 1e6 * rows[i].worst_s);
            printf("}");
        }
        printf("], \"frames_per_s\": %.6g, \"worst_bits_per_s\": %.6g, \"load\": %.6f, "
               "\"limit\": %.2f}\n", total_fps, total_bps, load, LOAD_LIMIT);
    } else if (fd) {
        printf("CAN FD bus load: %g Hz control rate, %d links (%d joints), %g bit/s arbitration, "
               "%g bit/s data\n", rate, links, nj, bitrate, data_bitrate);
        printf("%-18s %6s %4s %4s %10s %10s %9s %9s %7s\n", "frame", "id", "ids", "len", "frames/s",
               "worst bits", "arb bits", "worst us", "load %");
        for (int i = 0; i < nr; i++) {
            double fps = rows[i].hz * rows[i].ids;
            printf("%-18s 0x%03X%s %4d %4d %10.1f %10d %9d %9.2f %7.2f\n", rows[i].name, rows[i].id,
                   rows[i].ids > 1 ? "+" : " ", rows[i].ids, rows[i].dlc, fps, rows[i].worst_bits,
                   rows[i].arb_bits, 1e6 * rows[i].worst_s, 100 * fps * rows[i].worst_s);
        }
        printf("%-18s %6s %4s %4s %10.1f %10s %9s %9s %7.2f\n", "total", "", "", "", total_fps, "",
               "", "", 100 * load);
        printf("worst-case load %.1f %% of %g/%g bit/s (limit %.0f %%): %s\n", 100 * load, bitrate,
               data_bitrate, 100 * LOAD_LIMIT, load <= LOAD_LIMIT ? "fits" : "OVER THE LIMIT");
    } else {
        printf("CAN bus load: %g Hz control rate, %d links (%d joints), %g bit/s\n", rate, links,
               nj, bitrate);
        printf("%-16s %6s %4s %4s %10s %10s %11s %7s\n", "frame", "id", "ids", "dlc", "frames/s",
               "worst bits", "bits/s", "load %");
        for (int i = 0; i < nr; i++) {
            double fps = rows[i].hz * rows[i].ids;
            double bps = fps * rows[i].worst_bits;
            printf("%-16s 0x%03X%s %4d %4d %10.1f %10d %11.0f %7.2f\n", rows[i].name, rows[i].id,
                   rows[i].ids > 1 ? "+" : " ", rows[i].ids, rows[i].dlc, fps,
                   rows[i].worst_bits, bps, 100 * bps / bitrate);
        }
        printf("%-16s %6s %4s %4s %10.1f %10s %11.0f %7.2f\n", "total", "", "", "", total_fps, "",
               total_bps, 100 * load);
        printf("worst-case load %.1f %% of %g bit/s (limit %.0f %%): %s\n", 100 * load, bitrate,
               100 * LOAD_LIMIT, load <= LOAD_LIMIT ? "fits" : "OVER THE LIMIT");
    }
    return load <= LOAD_LIMIT ? 0 : 1;
}
