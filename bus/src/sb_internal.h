/* sb_internal.h: what the bus backends share (private to bus/). */
#ifndef SB_INTERNAL_H
#define SB_INTERNAL_H

#include <stdio.h>

#include "snakebus/sb_bus.h"

typedef struct {
    int (*send)(sb_bus *b, const sw_frame *f);
    int (*flush)(sb_bus *b);
    int (*recv)(sb_bus *b, sw_frame *f, int64_t timeout_us);
    void (*close)(sb_bus *b);
    /* CAN FD (NULL: the backend carries classic frames only): enable_fd switches the
     * backend to FD (0, or -1 with sb_error), then send_fd / recv_fd carry sw_fdframe. */
    int (*enable_fd)(sb_bus *b);
    int (*send_fd)(sb_bus *b, const sw_fdframe *f);
    int (*recv_fd)(sb_bus *b, sw_fdframe *f, int64_t timeout_us);
} sb_ops;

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
