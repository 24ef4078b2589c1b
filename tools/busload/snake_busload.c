/* snake-busload: frames per second and worst-case CAN bus load of the protocol
 * (docs/wire.md) for a control rate, a link count and a bit rate.
 *
 * Worst-case length of a classic CAN frame with an 11-bit identifier and n data
 * bytes, with bit stuffing (Davis et al., "Controller Area Network (CAN)
 * schedulability analysis", 2007): 8n + 47 + floor((34 + 8n - 1) / 4) bits. */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snakewire/sw_wire.h"

#define LOAD_LIMIT 0.70 /* design limit: worst-case load <= 70 % (docs/design.md) */

static void usage(FILE *out)
{
    fprintf(out,
            "usage: snake-busload [--rate HZ] [--links N] [--bitrate BPS] [--nav-hz HZ]\n"
            "                     [--telemetry] [--json]\n"
            "Frames per second per frame type and worst-case bus load (bit stuffing)\n"
            "of the snake robot's CAN protocol.\n"
            "  --rate HZ       control rate (default 500, i.e. a 2 ms period)\n"
            "  --links N       links of the robot, joints N-1 (default 6)\n"
            "  --bitrate BPS   CAN bit rate (default 1000000)\n"
            "  --nav-hz HZ     navigation command rate on the bus (default 10; 0: none)\n"
            "  --telemetry     include the controller's lockstep telemetry frames\n"
            "  --json          one JSON object instead of the table\n"
            "Exit status 0 when the load is within 70 %%, 1 when above, 2 on bad arguments.\n"
            "Examples:\n"
            "  snake-busload\n"
            "  snake-busload --rate 1000 --links 12 --bitrate 500000\n");
}

static int worst_bits(int n)
{
    return 8 * n + 47 + (34 + 8 * n - 1) / 4;
}

static double num(const char *opt, const char *s, double lo, double hi)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (errno || *end || end == s || !(v >= lo && v <= hi)) {
        fprintf(stderr, "snake-busload: --%s: '%s' is not a number in [%g, %g]\n", opt, s, lo, hi);
        usage(stderr);
        exit(2);
    }
    return v;
}

typedef struct {
    char name[24];
    unsigned id;
    int count; /* identifiers of this type (joints, torque groups) */
    int dlc;
    double hz; /* per identifier */
} row;

int main(int argc, char **argv)
{
    double rate = 500, bitrate = 1e6, nav_hz = 10;
    int links = 6, telemetry = 0, json = 0;
    static const struct option opts[] = {
        { "rate", required_argument, 0, 'r' },   { "links", required_argument, 0, 'n' },
        { "bitrate", required_argument, 0, 'b' }, { "nav-hz", required_argument, 0, 'v' },
        { "telemetry", no_argument, 0, 't' },     { "json", no_argument, 0, 'j' },
        { "help", no_argument, 0, 'h' },          { 0, 0, 0, 0 }
    };
    int c;
    while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
        switch (c) {
        case 'r': rate = num("rate", optarg, 1, 1e5); break;
        case 'n': links = (int)num("links", optarg, 2, SW_MAX_JOINTS + 1); break;
        case 'b': bitrate = num("bitrate", optarg, 1e3, 1e6); break;
        case 'v': nav_hz = num("nav-hz", optarg, 0, 1e4); break;
        case 't': telemetry = 1; break;
        case 'j': json = 1; break;
        case 'h': usage(stdout); return 0;
        default: usage(stderr); return 2;
        }
    }
    if (optind != argc) {
        fprintf(stderr, "snake-busload: unexpected argument '%s'\n", argv[optind]);
        usage(stderr);
        return 2;
    }
    int nj = links - 1;
    int groups = sw_torque_groups((uint8_t)nj);
    /* The rejects frame goes every round(rate / 10) periods (sc_port rejects_every). */
    int rej_every = (int)(rate / 10.0 + 0.5);
    if (rej_every < 1)
        rej_every = 1;
    row rows[16];
    int nr = 0;
    rows[nr++] = (row){ "SYNC", SW_ID_SYNC, 1, SW_DLC_SYNC, rate };
    rows[nr++] = (row){ "JOINT_STATE", SW_ID_JOINT_BASE, nj, SW_DLC_JOINT, rate };
    rows[nr++] = (row){ "IMU", SW_ID_IMU, 1, SW_DLC_IMU, rate };
    rows[nr++] = (row){ "BODY_VEL", SW_ID_BODY_VEL, 1, SW_DLC_BODY_VEL, rate };
    /* Full torque frames (3 joints, DLC 8), then the short last one if any. */
    int full = nj / SW_TORQUE_PER_FRAME, rem = nj % SW_TORQUE_PER_FRAME;
    if (full > 0)
        rows[nr++] = (row){ "TORQUE_CMD", SW_ID_TORQUE_BASE, full, 8, rate };
    if (rem > 0)
        rows[nr++] = (row){ "TORQUE_CMD_LAST", SW_ID_TORQUE_BASE + (unsigned)full, 1, 2 + 2 * rem, rate };
    (void)groups;
    rows[nr++] = (row){ "CTRL_STATUS", SW_ID_STATUS, 1, SW_DLC_STATUS, rate };
    rows[nr++] = (row){ "CTRL_REJECTS", SW_ID_REJECTS, 1, SW_DLC_REJECTS, rate / rej_every };
    if (nav_hz > 0)
        rows[nr++] = (row){ "NAV_CMD", SW_ID_NAV_CMD, 1, SW_DLC_NAV_CMD, nav_hz };
    if (telemetry)
        rows[nr++] = (row){ "CTRL_TELEM", SW_ID_TELEM, SW_TEL_COUNT(nj), SW_DLC_TELEM, rate };

    double total_fps = 0, total_bps = 0;
    for (int i = 0; i < nr; i++) {
        total_fps += rows[i].hz * rows[i].count;
        total_bps += rows[i].hz * rows[i].count * worst_bits(rows[i].dlc);
    }
    double load = total_bps / bitrate;
    if (json) {
        printf("{\"rate\": %g, \"links\": %d, \"bitrate\": %g, \"frames\": [", rate, links, bitrate);
        for (int i = 0; i < nr; i++)
            printf("%s{\"name\": \"%s\", \"id\": %u, \"ids\": %d, \"dlc\": %d, \"frames_per_s\": %.6g, "
                   "\"worst_bits\": %d}",
                   i ? ", " : "", rows[i].name, rows[i].id, rows[i].count, rows[i].dlc,
                   rows[i].hz * rows[i].count, worst_bits(rows[i].dlc));
        printf("], \"frames_per_s\": %.6g, \"worst_bits_per_s\": %.6g, \"load\": %.6f, "
               "\"limit\": %.2f}\n", total_fps, total_bps, load, LOAD_LIMIT);
    } else {
        printf("CAN bus load: %g Hz control rate, %d links (%d joints), %g bit/s\n", rate, links,
               nj, bitrate);
        printf("%-16s %6s %4s %4s %10s %10s %11s %7s\n", "frame", "id", "ids", "dlc", "frames/s",
               "worst bits", "bits/s", "load %");
        for (int i = 0; i < nr; i++) {
            double fps = rows[i].hz * rows[i].count;
            double bps = fps * worst_bits(rows[i].dlc);
            printf("%-16s 0x%03X%s %4d %4d %10.1f %10d %11.0f %7.2f\n", rows[i].name, rows[i].id,
                   rows[i].count > 1 ? "+" : " ", rows[i].count, rows[i].dlc, fps,
                   worst_bits(rows[i].dlc), bps, 100 * bps / bitrate);
        }
        printf("%-16s %6s %4s %4s %10.1f %10s %11.0f %7.2f\n", "total", "", "", "", total_fps, "",
               total_bps, 100 * load);
        printf("worst-case load %.1f %% of %g bit/s (limit %.0f %%): %s\n", 100 * load, bitrate,
               100 * LOAD_LIMIT, load <= LOAD_LIMIT ? "fits" : "OVER THE LIMIT");
    }
    return load <= LOAD_LIMIT ? 0 : 1;
}
