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
} sb_ops;

struct sb_bus {
    const sb_ops *ops;
    char name[160];
    char err[320];
    sb_stats stats;
    void *impl;
};

sb_bus *sb_new(const sb_ops *ops, const char *name, void *impl);
void sb_seterr(sb_bus *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* The bus a fault wrapper wraps, NULL for any other. */
sb_bus *sb_fault_inner(sb_bus *b);
sb_bus *sb_can_open(const char *iface, char *err, size_t errlen);
sb_bus *sb_slcan_open(const char *dev, char *err, size_t errlen);
sb_bus *sb_lcm_open(const char *url, char *err, size_t errlen);

#endif
