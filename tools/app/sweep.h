/* sweep.h: `snake-run --sweep SCENARIO --seeds K [--jobs J] [--shard I/N] [--resume]
 * [--out DIR]`: K cluttered fields (the scenario's obstacles.random with seeds base ..
 * base+K-1, the sensor's noise seed moved along) run on all cores, one forked worker per
 * core, each field a whole navigation run; reports success rate, collisions, timeouts and
 * time to goal, with a progress line on stderr.  With --out, each finished field is
 * appended to DIR/fields.jsonl as it finishes (sweep_journal.h), and the same command
 * resumes an interrupted sweep there.  --shard I/N (0 <= I < N) runs the fields k with
 * k mod N == I; `snake-run --merge DIR... --out DIR` joins the shards into what one
 * unsharded sweep writes.  docs/sweeps.md, docs/nav.md "Sweeps". */
#ifndef SNAKE_TOOLS_NAV_SWEEP_H
#define SNAKE_TOOLS_NAV_SWEEP_H

typedef struct {
    const char *scenario;
    const char *seeds;   /* K as given on the command line */
    int jobs;            /* 0: one per online core */
    const char *out;     /* may be NULL (no files) */
    int quiet;
    long shard_i, shard_n; /* 0/1: the whole sweep */
    int resume;          /* 1: DIR/fields.jsonl must exist and be of this sweep */
} app_sweep_opts;

/* "I/N" with 0 <= I < N <= max: 0, or the usage error printed and CLI_EXIT_USAGE. */
int app_sweep_shard_arg(const char *v, long max, long *i, long *n);

/* Returns the exit status (0 done, 1 a worker failed or a file could not be written,
 * 2 bad input, 130 interrupted). */
int app_sweep(const app_sweep_opts *o);

/* Joins DIR/fields.jsonl of each dir (shards of one sweep covering every field, in any
 * order; a field in two of them must have the same record) into out/fields.jsonl and
 * out/sweep.json, as the unsharded sweep writes them.  0, 1 cannot write, 2 bad input. */
int app_sweep_merge(char *const *dirs, int n_dirs, const char *out, int quiet);

#endif
