/* sc_port.c: controller side of the bus (see sc_port.h). */
#include "snakectl/sc_port.h"

#include <string.h>

void sc_port_init(sc_port *p, uint8_t n_links, uint16_t rejects_every)
{
    memset(p, 0, sizeof *p);
    p->n_joints = (uint8_t)(n_links > 1 ? n_links - 1 : 0);
    if (p->n_joints > SW_MAX_JOINTS)
        p->n_joints = SW_MAX_JOINTS;
    p->rejects_every = rejects_every;
    sw_rx_init(&p->rx);
    sw_tx_init(&p->tx);
}

/* The SYNC step window (sc_port.h, SC_PORT_SYNC_WINDOW): true to take the SYNC; the
 * sequence moves only then. */
static bool sync_in_sequence(sc_port *p, uint16_t step, bool end)
{
    const uint16_t d = (uint16_t)(step - p->sync_last);
    bool take;
    if (!end && p->sync_have && (step == p->sync_last)) {
        p->repeat = true; /* the plant asks again: not a new step */
        take = true;
    } else if (end) {
        /* the end names the step that will not come: the next one, or the last SYNC's
         * own when its period was cut short */
        take = p->sync_have && (d <= SC_PORT_SYNC_WINDOW);
    } else {
        const unsigned ahead = (unsigned)d - 1u; /* 0 wraps to a large value */
        take = !p->sync_have || (ahead < SC_PORT_SYNC_WINDOW);
        if (!take) {
            const bool next = (p->sync_cand_n != 0u) && (step == (uint16_t)(p->sync_cand + 1u));
            p->sync_cand_n = next ? (uint8_t)(p->sync_cand_n + 1u) : 1u;
            p->sync_cand = step;
            take = p->sync_cand_n >= SW_COUNTER_RESYNC;
        }
        if (take) {
            p->sync_have = true;
            p->sync_last = step;
            p->sync_cand_n = 0u;
        }
    }
    return take;
}

sw_result sc_port_rx(sc_port *p, const sw_frame *f)
{
    const uint32_t t_rx_us = p->rx_t;
    sw_msg m;
    /* A SYNC the step window refuses must leave the receiver as it was: keep its
     * counter slot to put back (sw_rx_accept has moved it by then). */
    const int ss = SW_SLOT_SYNC;
    const uint8_t s_last = p->rx.last[ss];
    const uint8_t s_seen = p->rx.seen[ss];
    sw_result r = sw_rx_accept(&p->rx, f, p->n_joints, &m);
    if (r != SW_OK)
        return r;
    sc_input *in = &p->in;
    in->rx_stamped = p->rx_stamp; /* (a port stamps every frame or none: sc_port.h) */
    switch (m.type) {
    case SW_T_JOINT:
        in->phi[m.index] = m.u.joint.angle;
        in->phi_rate[m.index] = m.u.joint.rate;
        in->joints_fresh |= (uint64_t)1 << m.index;
        in->t_rx_joint[m.index] = t_rx_us;
        break;
    case SW_T_IMU:
        in->imu_yaw = sc_port_take_yaw(p, (uint16_t)m.u.imu.yaw_raw);
        in->imu_rate = m.u.imu.rate;
        in->fresh |= SC_IN_IMU;
        in->t_rx_in[0] = t_rx_us;
        break;
    case SW_T_BODY_VEL:
        in->vel[0] = m.u.vel.vx;
        in->vel[1] = m.u.vel.vy;
        in->fresh |= SC_IN_VEL;
        in->t_rx_in[1] = t_rx_us;
        break;
    case SW_T_NAV_CMD:
        in->heading_cmd = m.u.nav.heading;
        in->speed_cmd = m.u.nav.speed;
        in->fresh |= SC_IN_CMD;
        in->t_rx_in[2] = t_rx_us;
        if (m.u.nav.flags & SW_NAV_FLAG_START)
            in->start = true;
        if (m.u.nav.flags & SW_NAV_FLAG_STOP)
            in->stop = true;
        p->nav_seen = true;
        break;
    case SW_T_SYNC:
        if (!sync_in_sequence(p, m.u.sync.step, (m.u.sync.flags & SW_SYNC_FLAG_END) != 0u)) {
            /* a sequence error like a counter out of its window: counted with those */
            p->rx.n.ok--;
            p->rx.n.counter++;
            /* the sequence as it was; the frame only feeds the resync candidate, as an
             * out-of-window counter does (one that resynchronised the counter stays
             * one short of it, so that plant restarts are still picked up) */
            const uint8_t ctr = (uint8_t)(f->data[1] & 0x0Fu);
            const uint8_t d = (uint8_t)((ctr - s_last) & 0x0Fu);
            const bool by_window = (s_seen != 0u) && (d >= 1u) && (d <= SW_COUNTER_WINDOW);
            p->rx.last[ss] = s_last;
            p->rx.seen[ss] = s_seen;
            p->rx.cand[ss] = ctr;
            p->rx.cand_n[ss] = by_window ? 1u : (uint8_t)(SW_COUNTER_RESYNC - 1u);
            return SW_REJ_COUNTER;
        }
        if (m.u.sync.flags & SW_SYNC_FLAG_END) {
            p->ended = true; /* not a period: the plant's run is over */
            break;
        }
        if (p->repeat) {
            break;
        }
        p->sync_seen = true;
        p->sync_step = m.u.sync.step;
        break;
    default:
        break; /* other nodes' outputs */
    }
    return SW_OK;
}


void sc_port_input(sc_port *p, sc_input *in)
{
    *in = p->in;
    p->in.fresh = 0;
    p->in.joints_fresh = 0;
    p->in.start = false;
    p->in.stop = false;
    p->sync_seen = false;
}

/* A peer silent past its timeout is a new peer (sc_port.h). */
static void forget_silent(sc_port *p, uint32_t faults)
{
    const uint32_t started = faults & ~p->faults_last;
    p->faults_last = faults;
    if ((started & SC_FAULT_SENSOR_TIMEOUT) != 0u) {
        /* the plant (and what it relays) is gone: every sequence starts afresh */
        (void)memset(p->rx.seen, 0, sizeof p->rx.seen);
        (void)memset(p->rx.cand_n, 0, sizeof p->rx.cand_n);
        p->sync_have = false;
        p->sync_cand_n = 0u;
    } else if ((started & SC_FAULT_CMD_TIMEOUT) != 0u) {
        sw_rx_forget(&p->rx, SW_ID_NAV_CMD);
    } else {
        /* no timeout started in this period */
    }
}

int sc_port_output(sc_port *p, const sc_output *o, const sc_input *in, uint16_t step,
                   bool telemetry, sw_frame *out)
{
    int n = 0;
    uint8_t groups = sw_torque_groups(p->n_joints);
    for (uint8_t g = 0; g < groups; g++) {
        uint8_t first = (uint8_t)(g * SW_TORQUE_PER_FRAME);
        uint8_t k = (uint8_t)(p->n_joints - first);
        if (k > SW_TORQUE_PER_FRAME)
            k = SW_TORQUE_PER_FRAME;
        sw_pack_torque(&p->tx, &out[n++], g, &o->tau[first], k);
    }
    if (telemetry) {
        /* the commands in use (after the controller's limits), as the log shows them */
        const float head[SW_TEL_PHI_REF] = { o->heading, o->heading_cmd, o->speed,
                                             o->speed_cmd, o->gamma_c, o->omega_c };
        (void)in;
        for (uint8_t i = 0; i < SW_TEL_PHI_REF; i++)
            sw_pack_telem(&p->tx, &out[n++], i, head[i]);
        for (uint8_t j = 0; j < p->n_joints; j++)
            sw_pack_telem(&p->tx, &out[n++], (uint8_t)(SW_TEL_PHI_REF + j), o->phi_ref[j]);
    }
    return n + sc_port_output_tail(p, o, step, &out[n]);
}

int sc_port_output_tail(sc_port *p, const sc_output *o, uint16_t step, sw_frame *out)
{
    int n = 0;
    forget_silent(p, o->faults);
    if (p->rejects_every != 0 && ++p->period_count >= p->rejects_every) {
        p->period_count = 0;
        sw_pack_rejects(&p->tx, &out[n++], &p->rx.n);
    }
    uint8_t faults = (uint8_t)(o->faults > 255u ? 255u : o->faults);
    /* Status last: a lockstep plant that sees the step echo has every frame before it. */
    sw_pack_status(&p->tx, &out[n++], (uint8_t)o->mode, faults, step);
    return n;
}
