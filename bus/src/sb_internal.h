/* sb_internal.h: what the bus backends share (private to bus/). */
#ifndef SB_INTERNAL_H
#define SB_INTERNAL_H

#include <stdio.h>
#include <string.h>

#include "snakebus/sb_bus.h"

/* recv and recv_fd give each frame's receive time in *rx_ns (never NULL here; the
 * contract of sb_recv_at).  recv NULL: sb_recv takes recv_fd's frame as
 * sb_fd_to_classic makes it. */
typedef struct {
    int (*send)(sb_bus *b, const sw_frame *f);
    int (*flush)(sb_bus *b);
    int (*recv)(sb_bus *b, sw_frame *f, int64_t *rx_ns, int64_t timeout_us);
    void (*close)(sb_bus *b);
    /* CAN FD (NULL: the backend carries classic frames only): enable_fd switches the
     * backend to FD (0, or -1 with sb_error), then send_fd / recv_fd carry sw_fdframe. */
    int (*enable_fd)(sb_bus *b);
    int (*send_fd)(sb_bus *b, const sw_fdframe *f);
    int (*recv_fd)(sb_bus *b, sw_fdframe *f, int64_t *rx_ns, int64_t timeout_us);
    /* Several classic frames at once (NULL: sb_send_many / sb_recv_many go frame by
     * frame).  send_many: 0 all n sent, 1 declined (nothing sent: they go one by one
     * through send), -1 error.  recv_many: the frames there now (no wait), at most max,
     * each as recv gives it (rx_ns may be NULL here). */
    int (*send_many)(sb_bus *b, const sw_frame *f, int n);
    int (*recv_many)(sb_bus *b, sw_frame *f, int64_t *rx_ns, int max);
} sb_ops;

/* A received FD-capable frame as the classic frame sb_recv hands over: one longer than 8
 * bytes is no classic frame, so it gets an identifier no table has (0x7FF) and its first
 * 8 bytes; the rest of f is zero. */
static inline void sb_fd_to_classic(const sw_fdframe *g, sw_frame *f)
{
    memset(f, 0, sizeof *f);
    f->id = g->len > 8 ? 0x7FF : g->id;
    f->dlc = g->len > 8 ? 8 : g->len;
    memcpy(f->data, g->data, f->dlc);
}

/* A classic frame as the FD-capable frame of the same bytes (flags 0: not an FD frame). */
static inline void sb_classic_to_fd(const sw_frame *f, sw_fdframe *g)
{
    memset(g, 0, sizeof *g);
    g->id = f->id;
    g->len = f->dlc > 8 ? 8 : f->dlc;
    memcpy(g->data, f->data, g->len);
}

/* A CLOCK_REALTIME time (ns: a kernel or LCM receive stamp) on sb_now_ns's clock
 * (CLOCK_MONOTONIC), by the offset between the two clocks now. */
int64_t sb_real_to_mono_ns(int64_t real_ns);

struct sb_bus {
    const sb_ops *ops;
    char name[160];
    char err[320];
    sb_stats stats;
    int own_stats; /* the backend counts tx_frames / tx_by_id itself (sb_fd) */
    void *impl;
};

sb_bus *sb_new(const sb_ops *ops, const char *name, void *impl);
void sb_seterr(sb_bus *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* The bus a fault wrapper wraps, NULL for any other. */
sb_bus *sb_fault_inner(sb_bus *b);
/* The bus the CAN FD layout wraps, NULL for any other. */
sb_bus *sb_fd_inner(sb_bus *b);
const sb_bus *sb_fd_inner_const(const sb_bus *b);
sb_bus *sb_can_open(const char *iface, char *err, size_t errlen);
sb_bus *sb_slcan_open(const char *dev, char *err, size_t errlen);
sb_bus *sb_lcm_open(const char *url, char *err, size_t errlen);

#endif
