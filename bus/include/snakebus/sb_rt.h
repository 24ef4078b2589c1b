/* sb_rt.h: real-time helpers of the bus processes: the monotonic clock, absolute
 * deadlines, and latency statistics (median, p99, max) without allocation in the loop. */
#ifndef SB_RT_H
#define SB_RT_H

#include <stddef.h>
#include <stdint.h>

int64_t sb_now_ns(void);                  /* CLOCK_MONOTONIC, ns */
void sb_sleep_until_ns(int64_t deadline); /* clock_nanosleep(TIMER_ABSTIME); returns early on a signal */

typedef struct {
    int64_t *v;   /* samples, ns */
    size_t n, cap;
    uint64_t dropped; /* samples beyond cap (not in the statistics) */
} sb_lat;

int sb_lat_init(sb_lat *l, size_t cap);
void sb_lat_add(sb_lat *l, int64_t ns);
/* Sorts the samples; q in [0, 1] -> nearest-rank quantile, ns (0 when empty). */
int64_t sb_lat_quantile(sb_lat *l, double q);
void sb_lat_free(sb_lat *l);

#endif
