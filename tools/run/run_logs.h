/* run_logs.h: a run's log files, log.csv and/or log.bin (docs/logs.md), as the scenario's
 * analysis.log_format (or a program's --log-format) asks.  Each is an atomic file: it
 * appears whole at commit, or not at all (error, abort).  A run cut short commits what ran:
 * log.bin then carries the flag "incomplete" (summary.json says "completed": false). */
#ifndef SNAKE_RUN_LOGS_H
#define SNAKE_RUN_LOGS_H

#include <stddef.h>
#include <stdio.h>

#include "atomic_file.h"
#include "binlog.h"
#include "loop.h"

typedef struct {
    int format;                 /* SCN_LOG_CSV, SCN_LOG_BINARY, SCN_LOG_BOTH */
    atomic_file csv, bin;
    blog_writer bw;
    char *csv_buf, *bin_buf;    /* stdio buffers, freed after the files close */
    char dir[4096];
} run_logs;

/* Opens DIR/log.csv and/or DIR/log.bin (temporary files until commit).  0, or -1 with
 * "PATH: cannot create: reason" in err. */
int run_logs_open(run_logs *g, const char *dir, int format, char *err, size_t errlen);
/* log.csv's stream for run_loop_init (NULL when only log.bin is written). */
FILE *run_logs_csv(const run_logs *g);
/* After run_loop_init: log.bin's header, and the loop writes its rows.  0, or -1. */
int run_logs_attach(run_logs *g, run_loop *L, char *err, size_t errlen);
/* log.bin's row count and flag (complete: the run ran to its end), then both files into
 * place; the format not written is removed from DIR when an earlier run left it there,
 * so that the folder holds one run's log.  0, or -1 with a message (nothing committed is
 * partial: a file that fails is removed). */
int run_logs_commit(run_logs *g, int complete, char *err, size_t errlen);
/* Removes the temporary files; safe after commit or on a zeroed struct. */
void run_logs_abort(run_logs *g);
/* "log.csv", "log.bin" or "log.csv and log.bin" as written to DIR, for messages. */
void run_logs_names(const run_logs *g, char *buf, size_t len);

#endif
