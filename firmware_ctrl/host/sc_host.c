/* sc_host.c: the controller's end of a lockstep period (see sc_host.h). */
#include "snakectl/sc_host.h"

#include <math.h>
#include <string.h>

uint32_t sc_host_step_t_us(long k, double tc)
{
    /* as the direct link in tools/run/loop.c: t = k Tc, microseconds, 32-bit wrap */
    double t = (double)k * tc;
    return (uint32_t)((uint64_t)llround(t * 1e6) & 0xffffffffu);
}

void sc_host_init(sc_host *c, int n_links, double tc)
{
    memset(c, 0, sizeof *c);
    /* rejected-frame counters at 10 Hz */
    long every = lround(0.1 / tc);
    sc_port_init(&c->port, (uint8_t)n_links, (uint16_t)(every < 1 ? 1 : every > 65535 ? 65535 : every));
    c->tc = tc;
}

static int host_rx(sc_host *c, const sw_frame *f, bool stamped, uint32_t t_rx_us,
                   sw_result *res)
{
    bool ended = c->port.ended;
    c->port.rx_stamp = stamped; /* (sc_port.h: the frame's receive time) */
    c->port.rx_t = t_rx_us;
    sw_result r = sc_port_rx(&c->port, f);
    c->port.rx_stamp = false;
    if (res) *res = r;
    if (r != SW_OK || f->id != SW_ID_SYNC || c->port.ended != ended) return 0;
    const uint8_t ctr = (uint8_t)(f->data[1] & 0x0Fu);
    c->sync_cmd = ((f->data[1] >> 4) & SW_SYNC_FLAG_CMD) != 0u;
    c->sync_gap = c->have_ctr && (uint8_t)((ctr - c->sync_ctr) & 0x0Fu) != 1u;
    c->have_ctr = true;
    c->sync_ctr = ctr;
    if (c->port.repeat) {
        c->port.repeat = false;
        return 2;
    }
    uint16_t raw = c->port.sync_step;
    if (!c->have_step) c->step = raw;
    else c->step += (int16_t)(uint16_t)(raw - c->last_raw); /* ahead, or back on a resync */
    c->last_raw = raw;
    c->have_step = true;
    c->syncs++;
    return 1;
}

int sc_host_rx(sc_host *c, const sw_frame *f, sw_result *res)
{
    return host_rx(c, f, false, 0u, res);
}

int sc_host_rx_at(sc_host *c, const sw_frame *f, uint32_t t_rx_us, sw_result *res)
{
    return host_rx(c, f, true, t_rx_us, res);
}

bool sc_host_ready(const sc_host *c)
{
    const sc_port *q = &c->port;
    const uint64_t all = q->n_joints >= 64 ? ~(uint64_t)0 : (((uint64_t)1 << q->n_joints) - 1u);
    const uint32_t need = SC_IN_IMU | SC_IN_VEL | (c->sync_cmd ? SC_IN_CMD : 0u);
    return (q->in.joints_fresh & all) == all && (q->in.fresh & need) == need;
}

void sc_host_input(sc_host *c, sc_input *in)
{
    sc_port_input(&c->port, in);
    in->t_us = sc_host_step_t_us(c->step, c->tc);
}

int sc_host_output(sc_host *c, const sc_output *o, const sc_input *in, bool telemetry,
                       sw_frame *out)
{
    return sc_port_output(&c->port, o, in, (uint16_t)(c->step & 0xFFFF), telemetry, out);
}

void sc_host_resend(sc_host *c, sw_frame *f, int n)
{
    for (int i = 0; i < n; i++) sw_protect(&c->port.tx, &f[i]);
}
