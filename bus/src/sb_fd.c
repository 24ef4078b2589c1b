/* sb_fd.c: the CAN FD layout over a bus that carries FD frames (contract in sb_bus.h,
 * sb_fd_layout; the layout in docs/wire.md, "CAN FD layout"). */
#include "sb_internal.h"

#include <stdlib.h>
#include <string.h>

#define FD_QUEUE 64 /* classic frames of one packed frame: 15 joints, or 10 torque groups */

typedef struct {
    sb_bus *inner;
    uint8_t nj;
    sw_fd_tx tx;
    sw_fd_rx rx;
    sw_tx ctx; /* the classic frames handed up are protected by this end */
    float ang[SW_MAX_JOINTS], rate[SW_MAX_JOINTS], tau[SW_MAX_JOINTS];
    uint64_t have_j, have_t; /* joints whose state / torque waits for its packed frame */
    sw_frame q[FD_QUEUE];
    int64_t q_ns; /* the receive time of the packed frame they stand for */
    int qh, qn;
} fd_impl;

/* Bits first .. first+k-1. */
static uint64_t span(unsigned first, unsigned k)
{
    uint64_t m = k >= 64 ? ~(uint64_t)0 : (((uint64_t)1 << k) - 1);
    return m << first;
}

static int put(sb_bus *b, const sw_fdframe *g)
{
    fd_impl *d = b->impl;
    if (sb_send_fd(d->inner, g)) {
        sb_seterr(b, "%s", sb_error(d->inner));
        return -1;
    }
    b->stats.tx_frames++;
    b->stats.tx_by_id[g->id & 0x7FF]++;
    return 0;
}

/* The packed frames whose joints are all there. */
static int pack_ready(sb_bus *b)
{
    fd_impl *d = b->impl;
    for (uint8_t g = 0; g < sw_fd_joint_groups(d->nj); g++) {
        unsigned first = g * SW_FD_JOINTS_PER_FRAME;
        unsigned k = d->nj - first < SW_FD_JOINTS_PER_FRAME ? d->nj - first : SW_FD_JOINTS_PER_FRAME;
        uint64_t m = span(first, k);
        if ((d->have_j & m) != m) continue;
        sw_fdframe f;
        sw_fd_pack_joints(&d->tx, &f, g, &d->ang[first], &d->rate[first], (uint8_t)k);
        d->have_j &= ~m;
        if (put(b, &f)) return -1;
    }
    for (uint8_t g = 0; g < sw_fd_torque_groups(d->nj); g++) {
        unsigned first = g * SW_FD_TORQUE_PER_FRAME;
        unsigned k = d->nj - first < SW_FD_TORQUE_PER_FRAME ? d->nj - first : SW_FD_TORQUE_PER_FRAME;
        uint64_t m = span(first, k);
        if ((d->have_t & m) != m) continue;
        sw_fdframe f;
        sw_fd_pack_torque(&d->tx, &f, g, &d->tau[first], (uint8_t)k);
        d->have_t &= ~m;
        if (put(b, &f)) return -1;
    }
    return 0;
}

static int fd_send(sb_bus *b, const sw_frame *f)
{
    fd_impl *d = b->impl;
    sw_msg m;
    const int joint = f->id >= SW_ID_JOINT_BASE && f->id < SW_ID_JOINT_BASE + SW_MAX_JOINTS;
    const int torque = f->id >= SW_ID_TORQUE_BASE && f->id < SW_ID_TORQUE_BASE + SW_MAX_TORQUE_GROUPS;
    if (joint || torque) {
        if (sw_unpack(f, d->nj, &m) != SW_OK) {
            sb_seterr(b, "%s: frame 0x%03X is not one of this robot's (%u joints)", b->name,
                      f->id, d->nj);
            return -1;
        }
        if (joint) {
            d->ang[m.index] = m.u.joint.angle;
            d->rate[m.index] = m.u.joint.rate;
            d->have_j |= (uint64_t)1 << m.index;
        } else {
            for (uint8_t i = 0; i < m.u.torque.n; i++)
                d->tau[m.index * SW_TORQUE_PER_FRAME + i] = m.u.torque.tau[i];
            d->have_t |= span((unsigned)m.index * SW_TORQUE_PER_FRAME, m.u.torque.n);
        }
        return pack_ready(b);
    }
    sw_fdframe g;
    memset(&g, 0, sizeof g);
    g.id = f->id;
    g.len = f->dlc > 8 ? 8 : f->dlc;
    g.flags = SW_FD_FDF | SW_FD_BRS;
    memcpy(g.data, f->data, g.len);
    return put(b, &g);
}

static int fd_flush(sb_bus *b)
{
    fd_impl *d = b->impl;
    /* a group not complete by the end of the period is not sent (its frames were not all
     * given): it would carry joints of two periods */
    d->have_j = d->have_t = 0;
    if (sb_flush(d->inner)) {
        sb_seterr(b, "%s", sb_error(d->inner));
        return -1;
    }
    return 0;
}

/* The classic frames an accepted packed frame stands for, into the queue. */
static void expand(fd_impl *d, const sw_fdmsg *m)
{
    d->qh = d->qn = 0;
    if (m->type == SW_FD_T_JOINTS) {
        for (uint8_t i = 0; i < m->n; i++)
            sw_pack_joint(&d->ctx, &d->q[d->qn++], (uint8_t)(m->first + i), m->a[i], m->b[i]);
        return;
    }
    for (unsigned j = 0; j < m->n; j += SW_TORQUE_PER_FRAME) {
        unsigned k = m->n - j < SW_TORQUE_PER_FRAME ? m->n - j : SW_TORQUE_PER_FRAME;
        sw_pack_torque(&d->ctx, &d->q[d->qn++], (uint8_t)((m->first + j) / SW_TORQUE_PER_FRAME),
                       &m->a[j], (uint8_t)k);
    }
}

static int fd_recv(sb_bus *b, sw_frame *f, int64_t *rx_ns, int64_t timeout_us)
{
    fd_impl *d = b->impl;
    for (;;) {
        if (d->qn > 0) {
            *f = d->q[d->qh++];
            *rx_ns = d->q_ns;
            d->qn--;
            return 1;
        }
        sw_fdframe g;
        int64_t t = 0;
        int r = sb_recv_fd_at(d->inner, &g, &t, timeout_us);
        if (r < 0) sb_seterr(b, "%s", sb_error(d->inner));
        if (r != 1) return r;
        if (sw_fd_is_packed(g.id)) {
            sw_fdmsg m;
            if (sw_fd_rx_accept(&d->rx, &g, d->nj, &m) == SW_OK) {
                expand(d, &m);
                d->q_ns = t;
            }
            continue; /* a rejected one is counted and changes nothing */
        }
        if (g.len > 8) { /* no frame of the table is that long */
            d->rx.n.length++;
            continue;
        }
        sb_fd_to_classic(&g, f);
        *rx_ns = t;
        return 1;
    }
}

static void fd_close(sb_bus *b)
{
    fd_impl *d = b->impl;
    sb_close(d->inner);
    free(d);
}

static const sb_ops fd_ops = { fd_send, fd_flush, fd_recv, fd_close, NULL, NULL, NULL, NULL, NULL };

sb_bus *sb_fd_inner(sb_bus *b)
{
    return b && b->ops == &fd_ops ? ((fd_impl *)b->impl)->inner : NULL;
}

const sb_bus *sb_fd_inner_const(const sb_bus *b)
{
    return b && b->ops == &fd_ops ? ((const fd_impl *)b->impl)->inner : NULL;
}

const sw_counts *sb_fd_get_counts(const sb_bus *b)
{
    return b && b->ops == &fd_ops ? &((const fd_impl *)b->impl)->rx.n : NULL;
}

sb_bus *sb_fd_layout(sb_bus *inner, uint8_t n_joints, char *err, size_t errlen)
{
    if (!inner) return NULL;
    if (sb_enable_fd(inner)) {
        snprintf(err, errlen, "%s", sb_error(inner));
        sb_close(inner);
        return NULL;
    }
    fd_impl *d = calloc(1, sizeof *d);
    char name[200];
    snprintf(name, sizeof name, "%s (CAN FD)", sb_name(inner));
    sb_bus *b = d ? sb_new(&fd_ops, name, d) : NULL;
    if (!b) {
        free(d);
        snprintf(err, errlen, "%s: out of memory", sb_name(inner));
        sb_close(inner);
        return NULL;
    }
    d->inner = inner;
    d->nj = n_joints > SW_MAX_JOINTS ? SW_MAX_JOINTS : n_joints;
    sw_fd_tx_init(&d->tx);
    sw_fd_rx_init(&d->rx);
    sw_tx_init(&d->ctx);
    b->own_stats = 1;
    return b;
}
