/* bench_fmt.c: ns per number of log.csv's formatter run_fmt_g9 (tools/run/run_fmt.h) against
 * snprintf "%.9g", on the numbers of a log.csv (every field, as parsed by strtod), medians
 * of interleaved batches of thread CPU time; and whether every output is the same.
 *   bench_fmt LOG.csv */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "run_fmt.h"

#define REPS 11

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return 1e9 * (double)ts.tv_sec + (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: bench_fmt LOG.csv\n");
        return 2;
    }
    FILE *f = fopen(argv[1], "r");
    if (!f) {
        fprintf(stderr, "bench_fmt: %s: cannot open\n", argv[1]);
        return 2;
    }
    size_t cap = 1 << 20, n = 0;
    double *v = malloc(cap * sizeof *v);
    char line[65536];
    int first = 1;
    while (v && fgets(line, sizeof line, f)) {
        if (first) { /* the header */
            first = 0;
            continue;
        }
        for (char *p = strtok(line, ",\n"); p; p = strtok(NULL, ",\n")) {
            if (n == cap) {
                double *w = realloc(v, 2 * cap * sizeof *v);
                if (!w) break;
                v = w;
                cap *= 2;
            }
            v[n++] = strtod(p, NULL);
        }
    }
    fclose(f);
    if (!v || n == 0) {
        fprintf(stderr, "bench_fmt: %s: no numbers\n", argv[1]);
        return 2;
    }
    char a[64], b[64];
    long same = 0, fast = 0;
    for (size_t i = 0; i < n; i++) {
        run_fmt_g9(a, v[i]);
        snprintf(b, sizeof b, "%.9g", v[i]);
        same += strcmp(a, b) == 0;
        fast += run_fmt_g9_fast(a, v[i]) >= 0;
    }
    double ts[REPS], tf[REPS];
    volatile size_t sink = 0;
    for (int r = 0; r < REPS; r++) {
        double t0 = now_ns();
        for (size_t i = 0; i < n; i++) sink += (size_t)snprintf(b, sizeof b, "%.9g", v[i]);
        ts[r] = (now_ns() - t0) / (double)n;
        t0 = now_ns();
        for (size_t i = 0; i < n; i++) sink += (size_t)run_fmt_g9(a, v[i]);
        tf[r] = (now_ns() - t0) / (double)n;
    }
    qsort(ts, REPS, sizeof ts[0], cmp_double);
    qsort(tf, REPS, sizeof tf[0], cmp_double);
    printf("formatting the %zu numbers of %s (medians of %d interleaved passes, thread CPU):\n"
           "  snprintf %%.9g %6.1f ns per number\n  run_fmt_g9       %6.1f ns per number  (%.1fx faster; "
           "%.1f %% on its exact fast path)\n  identical output: %ld of %zu%s\n",
           n, argv[1], REPS, ts[REPS / 2], tf[REPS / 2], ts[REPS / 2] / tf[REPS / 2],
           100.0 * (double)fast / (double)n, same, n, same == (long)n ? "" : "  MISMATCH");
    free(v);
    return same == (long)n ? 0 : 1;
}
