/* A run's log files (run_logs.h). */
#include "run_logs.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "scenario.h"

#define RUN_LOGS_BUF (1 << 20)

static int wants_csv(const run_logs *g) { return g->format != SCN_LOG_BINARY; }
static int wants_bin(const run_logs *g) { return g->format != SCN_LOG_CSV; }

int run_logs_open(run_logs *g, const char *dir, int format, char *err, size_t errlen)
{
    memset(g, 0, sizeof *g);
    g->format = format;
    snprintf(g->dir, sizeof g->dir, "%s", dir);
    char path[4200];
    if (wants_csv(g)) {
        snprintf(path, sizeof path, "%s/log.csv", dir);
        if (atomic_file_open(&g->csv, path, err, errlen)) goto fail;
        if ((g->csv_buf = malloc(RUN_LOGS_BUF))) setvbuf(g->csv.f, g->csv_buf, _IOFBF, RUN_LOGS_BUF);
    }
    if (wants_bin(g)) {
        snprintf(path, sizeof path, "%s/log.bin", dir);
        if (atomic_file_open(&g->bin, path, err, errlen)) goto fail;
        if ((g->bin_buf = malloc(RUN_LOGS_BUF))) setvbuf(g->bin.f, g->bin_buf, _IOFBF, RUN_LOGS_BUF);
    }
    return 0;
fail:
    run_logs_abort(g);
    return -1;
}

FILE *run_logs_csv(const run_logs *g) { return wants_csv(g) ? g->csv.f : NULL; }

int run_logs_attach(run_logs *g, run_loop *L, char *err, size_t errlen)
{
    if (!wants_bin(g)) return 0;
    char e[512];
    if (run_loop_binlog(L, &g->bw, g->bin.f, e, sizeof e)) {
        snprintf(err, errlen, "%s/log.bin: %s", g->dir, e);
        return -1;
    }
    return 0;
}

static void free_bufs(run_logs *g)
{
    free(g->csv_buf);
    free(g->bin_buf);
    g->csv_buf = g->bin_buf = NULL;
}

int run_logs_commit(run_logs *g, int complete, char *err, size_t errlen)
{
    char e[512];
    if (wants_bin(g) && blog_finish(&g->bw, complete, e, sizeof e)) {
        snprintf(err, errlen, "%s/log.bin: %s", g->dir, e);
        run_logs_abort(g);
        return -1;
    }
    if ((wants_csv(g) && atomic_file_commit(&g->csv, err, errlen)) ||
        (wants_bin(g) && atomic_file_commit(&g->bin, err, errlen))) {
        run_logs_abort(g);
        return -1;
    }
    free_bufs(g);
    char stale[4200];
    snprintf(stale, sizeof stale, "%s/%s", g->dir, wants_csv(g) ? "log.bin" : "log.csv");
    if (g->format != SCN_LOG_BOTH && unlink(stale) != 0 && errno != ENOENT) {
        snprintf(err, errlen, "%s: cannot remove an earlier run's log: %s", stale, strerror(errno));
        return -1;
    }
    return 0;
}

void run_logs_abort(run_logs *g)
{
    atomic_file_abort(&g->csv);
    atomic_file_abort(&g->bin);
    free_bufs(g);
}

void run_logs_names(const run_logs *g, char *buf, size_t len)
{
    snprintf(buf, len, "%s", g->format == SCN_LOG_CSV      ? "log.csv"
                             : g->format == SCN_LOG_BINARY ? "log.bin"
                                                           : "log.csv and log.bin");
}
