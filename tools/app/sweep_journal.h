/* sweep_journal.h: a sweep's results on disk, DIR/fields.jsonl (docs/sweeps.md).
 *
 * One JSON object per line: a header naming the sweep (program and its hash, scenario and
 * its hash, field count, base seeds, shard "i/n"), then one record per finished field,
 * appended in one write(2) and fdatasync'd as the field finishes.  Every line ends with
 * ,"crc":"xxxxxxxx"} : the CRC-32 (IEEE 802.3) of the line's bytes before that key, so a
 * torn or altered line is detected.  Doubles are written with 17 significant digits (or
 * "nan", "inf", "-inf") and read back to the same bits.  A sweep that has all its fields
 * rewrites the file in field order, so that its bytes depend only on the results. */
#ifndef SNAKE_TOOLS_APP_SWEEP_JOURNAL_H
#define SNAKE_TOOLS_APP_SWEEP_JOURNAL_H

#include <stddef.h>
#include <stdint.h>

#include "nav_run.h"

#define SJ_LINE_MAX 8192
#define SJ_FILE "fields.jsonl"

/* One field's result (also what a sweep worker sends back: fixed-size, < PIPE_BUF). */
typedef struct {
    int field;          /* field index 0..K-1 */
    int status;         /* 0 ran, -1 the run failed (message in err), 1 interrupted (no result) */
    nt_run_result r;
    double t_end;       /* simulated time at the end, s */
    char err[200];
} sj_result;

typedef struct {
    char program[64];       /* "snake-run 0.1.0" */
    char program_hash[32];  /* FNV-1a 64 of the executable, hex */
    char scenario[1024];    /* the path as given */
    char scenario_hash[32]; /* FNV-1a 64 of the scenario file's bytes, hex */
    long fields;            /* K */
    long long field_seed;   /* obstacles.random.seed of field 0 */
    long long noise_seed;   /* sensor seed of field 0 */
    long shard_i, shard_n;  /* this file holds fields k with k % shard_n == shard_i */
} sj_header;

/* Same sweep (every header item but the shard). */
int sj_same_sweep(const sj_header *a, const sj_header *b);
/* The first item in which a and b differ ("fields 40 and 20"), for a message. */
void sj_header_diff(const sj_header *a, const sj_header *b, char *buf, size_t n);

/* FNV-1a 64 of a file's bytes as 16 hex digits into hex[17]; 0, or -1 (errno). */
int sj_hash_file(const char *path, char hex[32]);

/* The lines, '\n' included; the length, or -1 when it does not fit. */
int sj_format_header(const sj_header *h, char *buf, size_t n);
int sj_format_record(const sj_result *m, long long seed, char *buf, size_t n);

/* The contents of a journal.  res/got are indexed by field (K = header.fields entries). */
typedef struct {
    sj_header h;
    sj_result *res;
    char *got;
    long n_records;
    long good_bytes;     /* bytes up to the end of the last good line */
    int dropped_tail;    /* 1: a partial or damaged last line was left out */
} sj_journal;

/* Reads path.  0 read; 1 no such file; -1 unreadable or damaged (a line other than the
 * last is bad, a record out of range, of another shard, or twice): "path:LINE: what" in
 * err.  A bad last line (a write cut short) is dropped, not an error. */
int sj_read(const char *path, sj_journal *j, char *err, size_t errlen);
void sj_free(sj_journal *j);

/* Writes header and the records of got[] (field order) to path atomically. */
int sj_write_sorted(const char *path, const sj_header *h, const sj_result *res,
                    const char *got, char *err, size_t errlen);

/* Appends one line with a single write and fdatasync; 0 or -1 (errno). */
int sj_append(int fd, const char *line, size_t len);

#endif
