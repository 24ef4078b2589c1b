/* sb_rt.c: monotonic clock, absolute-deadline sleep, latency quantiles. */
#include "snakebus/sb_rt.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <time.h>

int64_t sb_now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

void sb_sleep_until_ns(int64_t deadline)
{
    struct timespec ts = { (time_t)(deadline / 1000000000), (long)(deadline % 1000000000) };
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL); /* EINTR: the caller checks its flag */
}

int sb_lat_init(sb_lat *l, size_t cap)
{
    l->n = 0;
    l->cap = cap;
    l->dropped = 0;
    l->v = malloc((cap ? cap : 1) * sizeof *l->v);
    return l->v ? 0 : -1;
}

void sb_lat_add(sb_lat *l, int64_t ns)
{
    if (l->n < l->cap) l->v[l->n++] = ns;
    else l->dropped++;
}

static int cmp64(const void *a, const void *b)
{
    int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

int64_t sb_lat_quantile(sb_lat *l, double q)
{
    if (l->n == 0) return 0;
    qsort(l->v, l->n, sizeof *l->v, cmp64);
    size_t k = (size_t)ceil(q * (double)l->n);
    if (k < 1) k = 1;
    if (k > l->n) k = l->n;
    return l->v[k - 1];
}

void sb_lat_free(sb_lat *l)
{
    free(l->v);
    l->v = NULL;
}
