/* sw_busload.c: the bus-load report of the protocol (contract in sw_busload.h). */
#include "snakewire/sw_busload.h"

#include <stdio.h>

#include "snakewire/sw_fd.h"
#include "snakewire/sw_wire.h"

int sw_busload_worst_bits(int n)
{
    return 8 * n + 47 + (34 + 8 * n - 1) / 4;
}

int sw_busload_fd_worst_bits(int n, int *arb)
{
    const int a = 17 + 4 + 13;
    const int d = 5 + 8 * n + (22 + 8 * n - 1) / 4 - 4 + (n <= 16 ? 27 : 32);
    if (arb) *arb = a;
    return a + d;
}

static void add(sw_busload_report *r, const sw_busload_cfg *c, const char *name, unsigned id,
                int ids, int dlc, double hz)
{
    sw_busload_row *w = &r->rows[r->n_rows++];
    snprintf(w->name, sizeof w->name, "%s", name);
    w->id = id;
    w->ids = ids;
    w->dlc = dlc;
    w->hz = hz;
    if (c->fd) {
        const double data = c->data_bitrate > 0.0 ? c->data_bitrate : SW_BUSLOAD_FD_DATA_BITRATE;
        w->worst_bits = sw_busload_fd_worst_bits(dlc, &w->arb_bits);
        w->worst_s = w->arb_bits / c->bitrate + (w->worst_bits - w->arb_bits) / data;
    } else {
        w->worst_bits = w->arb_bits = sw_busload_worst_bits(dlc);
        w->worst_s = w->worst_bits / c->bitrate;
    }
}

/* The packed rows of the FD layout: full frames of per joints, then the short last. */
static void add_packed(sw_busload_report *r, const sw_busload_cfg *c, const char *name,
                       const char *last, unsigned base, int nj, int per, int bytes)
{
    int full = nj / per, rem = nj % per;
    if (full > 0)
        add(r, c, name, base, full, sw_fd_len((unsigned)(SW_FD_HEADER + bytes * per)), c->rate);
    if (rem > 0)
        add(r, c, last, base + (unsigned)full, 1, sw_fd_len((unsigned)(SW_FD_HEADER + bytes * rem)),
            c->rate);
}

int sw_busload(const sw_busload_cfg *c, sw_busload_report *r)
{
    if (!c || !r || !(c->rate > 0.0) || !(c->bitrate > 0.0) || !(c->nav_hz >= 0.0) ||
        c->links < 2 || c->links > SW_MAX_JOINTS + 1 || !(c->data_bitrate >= 0.0))
        return -1;
    int nj = c->links - 1;
    r->n_rows = 0;
    /* The rejects frame goes every round(rate / 10) periods (sc_port rejects_every). */
    int rej_every = (int)(c->rate / 10.0 + 0.5);
    if (rej_every < 1) rej_every = 1;
    add(r, c, "SYNC", SW_ID_SYNC, 1, SW_DLC_SYNC, c->rate);
    if (c->fd)
        add_packed(r, c, "JOINT_STATES_FD", "JOINT_STATES_FD_L", SW_FD_ID_JOINTS_BASE, nj,
                   SW_FD_JOINTS_PER_FRAME, 4);
    else
        add(r, c, "JOINT_STATE", SW_ID_JOINT_BASE, nj, SW_DLC_JOINT, c->rate);
    add(r, c, "IMU", SW_ID_IMU, 1, SW_DLC_IMU, c->rate);
    add(r, c, "BODY_VEL", SW_ID_BODY_VEL, 1, SW_DLC_BODY_VEL, c->rate);
    if (c->fd) {
        add_packed(r, c, "TORQUE_CMD_FD", "TORQUE_CMD_FD_L", SW_FD_ID_TORQUE_BASE, nj,
                   SW_FD_TORQUE_PER_FRAME, 2);
    } else {
        /* Full torque frames (3 joints, DLC 8), then the short last one if any. */
        int full = nj / SW_TORQUE_PER_FRAME, rem = nj % SW_TORQUE_PER_FRAME;
        if (full > 0) add(r, c, "TORQUE_CMD", SW_ID_TORQUE_BASE, full, 8, c->rate);
        if (rem > 0)
            add(r, c, "TORQUE_CMD_LAST", SW_ID_TORQUE_BASE + (unsigned)full, 1, 2 + 2 * rem,
                c->rate);
    }
    add(r, c, "CTRL_STATUS", SW_ID_STATUS, 1, SW_DLC_STATUS, c->rate);
    add(r, c, "CTRL_REJECTS", SW_ID_REJECTS, 1, SW_DLC_REJECTS, c->rate / rej_every);
    if (c->nav_hz > 0) add(r, c, "NAV_CMD", SW_ID_NAV_CMD, 1, SW_DLC_NAV_CMD, c->nav_hz);
    if (c->telemetry) add(r, c, "CTRL_TELEM", SW_ID_TELEM, SW_TEL_COUNT(nj), SW_DLC_TELEM, c->rate);
    r->frames_per_s = r->bits_per_s = 0.0;
    double busy = 0.0;
    for (int i = 0; i < r->n_rows; i++) {
        r->frames_per_s += r->rows[i].hz * r->rows[i].ids;
        r->bits_per_s += r->rows[i].hz * r->rows[i].ids * r->rows[i].worst_bits;
        busy += r->rows[i].hz * r->rows[i].ids * r->rows[i].worst_s;
    }
    if (c->fd) {
        r->load = busy;
        r->bits_per_s = busy * c->bitrate;
    } else {
        r->load = r->bits_per_s / c->bitrate; /* the classic figure, as it always was */
    }
    return 0;
}

int sw_busload_check(const sw_busload_cfg *c, double limit, char *msg, size_t len)
{
    sw_busload_report r;
    if (sw_busload(c, &r)) {
        snprintf(msg, len, "bus load: configuration out of range");
        return -1;
    }
    char bus[64];
    if (c->fd)
        snprintf(bus, sizeof bus, "CAN FD load %.1f %% of %g/%g bit/s", 100.0 * r.load, c->bitrate,
                 c->data_bitrate > 0.0 ? c->data_bitrate : SW_BUSLOAD_FD_DATA_BITRATE);
    else
        snprintf(bus, sizeof bus, "CAN load %.1f %% of %g bit/s", 100.0 * r.load, c->bitrate);
    if (r.load <= limit) {
        snprintf(msg, len, "worst-case %s at %g Hz, %d links (limit %.0f %%): fits", bus,
                 c->rate, c->links, 100.0 * limit);
        return 0;
    }
    /* What fits: fewer links at this rate, or a lower rate for these links. */
    sw_busload_cfg t = *c;
    int links_fit = 0;
    for (t.links = c->links - 1; t.links >= 2; t.links--) {
        sw_busload_report q;
        if (sw_busload(&t, &q) == 0 && q.load <= limit) { links_fit = t.links; break; }
    }
    t = *c;
    double lo = 0.0, hi = c->rate; /* the highest rate that fits, by bisection */
    for (int i = 0; i < 60; i++) {
        sw_busload_report q;
        t.rate = 0.5 * (lo + hi);
        if (sw_busload(&t, &q) == 0 && q.load <= limit) lo = t.rate;
        else hi = t.rate;
    }
    char fit[160];
    if (links_fit)
        snprintf(fit, sizeof fit, "at most %d links at %g Hz", links_fit, c->rate);
    else
        snprintf(fit, sizeof fit, "no link count at %g Hz", c->rate);
    snprintf(msg, len, "worst-case %s at %g Hz, %d links (%.0f frames/s, %.0f bit/s) is over "
             "the %.0f %% limit: %s fits, or at most %.4g Hz (a control period of at least "
             "%.4g ms) for %d links%s%s", bus, c->rate, c->links, r.frames_per_s, r.bits_per_s,
             100.0 * limit, fit, lo, 1e3 / lo, c->links, c->telemetry ? ", or no telemetry" : "",
             c->fd ? "" : ", or the CAN FD layout (bus.layout \"fd\")");
    return 1;
}
