/* binlog.h: log.bin, the binary form of log.csv (docs/logs.md, "log.bin").
 *
 * Little-endian throughout.  A 32-byte header: magic "\x89SNKLOG\n", u32 version (1),
 * u32 flags (bit 0: the run completed; 0: interrupted, the rows are what ran), u32 ncols
 * (1 .. BLOG_MAX_COLS), u32 names_len (bytes of the names block, a multiple of 8, at most
 * BLOG_MAX_NAMES), u64 nrows (written when the writer closes).  Then the names block: per
 * column its name and its unit, each NUL-terminated, zero-padded to names_len.  Then nrows
 * rows of ncols IEEE-754 float64.  The file is exactly 32 + names_len + 8 ncols nrows bytes.
 *
 * The writer streams rows to a FILE (the atomic temporary file of the run) and patches
 * nrows and flags in at the end; the reader checks the header against the file's size
 * before it allocates anything, so no input makes it use more than the names block. */
#ifndef SNAKE_BINLOG_H
#define SNAKE_BINLOG_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#define BLOG_MAGIC "\x89SNKLOG\n"
#define BLOG_MAGIC_LEN 8
#define BLOG_VERSION 1u
#define BLOG_HEADER_LEN 32
#define BLOG_FLAG_COMPLETE 1u
#define BLOG_MAX_COLS 4096          /* as log.csv's readers */
#define BLOG_MAX_NAMES (1L << 20)   /* names block, bytes */
#define BLOG_MAX_NAME 255           /* a name or a unit, characters */
#define BLOG_ERR_LEN 512

/* ---- writer ---- */

typedef struct blog_writer_s {
    FILE *f;
    int ncols;
    uint64_t nrows;
    int failed;       /* a write failed (errno kept in err_no) */
    int err_no;
} blog_writer;

/* Writes the header (nrows 0 until blog_finish) and the names block: names[c] and units[c]
 * (units may be NULL: every unit ""), printable ASCII without ',' in a name.  0, or -1 with
 * a message in err. */
int blog_begin(blog_writer *w, FILE *f, int ncols, const char *const *names,
               const char *const *units, char *err, size_t errlen);
/* Appends one row of ncols values (a failed write is reported by blog_finish). */
void blog_row(blog_writer *w, const double *v);
/* Writes nrows and the flags (complete: the run ran to its end) into the header and
 * flushes; the file stays open (the caller commits it).  0, or -1 with a message. */
int blog_finish(blog_writer *w, int complete, char *err, size_t errlen);

/* ---- reader ---- */

typedef struct {
    FILE *f;
    const char *path;   /* for messages */
    uint32_t version, flags;
    int ncols;
    uint64_t nrows;
    char *names_block;  /* names_len bytes */
    const char **names;  /* (ncols) into names_block */
    const char **units;  /* (ncols) */
    uint64_t row;       /* rows read so far */
    int own;            /* f opened here */
} blog_reader;

/* Does the buffer start like a binary log (its magic)? */
int blog_is_binary(const void *buf, size_t len);
/* Opens path, reads and checks the header against the file's size.  0, or -1 with a
 * one-line "PATH: what is wrong" in err. */
int blog_open(blog_reader *r, const char *path, char err[BLOG_ERR_LEN]);
/* The same on an open stream of size bytes (not closed by blog_close). */
int blog_open_stream(blog_reader *r, FILE *f, const char *path, uint64_t size, char err[BLOG_ERR_LEN]);
/* Reads the next row into v (ncols values): 1, 0 after the last, -1 with a message. */
int blog_read_row(blog_reader *r, double *v, char err[BLOG_ERR_LEN]);
/* Reads up to max rows into v (row-major): the count read, or -1 with a message. */
long blog_read_rows(blog_reader *r, double *v, long max, char err[BLOG_ERR_LEN]);
void blog_close(blog_reader *r);

#endif
