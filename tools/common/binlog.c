/* log.bin writer and reader (binlog.h, docs/logs.md). */
#include "binlog.h"

#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int fail(char *err, size_t errlen, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
    return -1;
}

static void put_u32(unsigned char *p, uint32_t v)
{
    for (int i = 0; i < 4; i++) p[i] = (unsigned char)(v >> (8 * i));
}

static void put_u64(unsigned char *p, uint64_t v)
{
    for (int i = 0; i < 8; i++) p[i] = (unsigned char)(v >> (8 * i));
}

static uint32_t get_u32(const unsigned char *p)
{
    uint32_t v = 0;
    for (int i = 3; i >= 0; i--) v = (v << 8) | p[i];
    return v;
}

static uint64_t get_u64(const unsigned char *p)
{
    uint64_t v = 0;
    for (int i = 7; i >= 0; i--) v = (v << 8) | p[i];
    return v;
}

static int host_le(void)
{
    const uint16_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 1;
}

/* A name or unit: at most BLOG_MAX_NAME printable ASCII characters (name: not empty, no
 * comma, which would break the CSV header). */
static const char *bad_text(const char *s, int is_name)
{
    size_t n = strlen(s);
    if (is_name && n == 0) return "is empty";
    if (n > BLOG_MAX_NAME) return "is longer than 255 characters";
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c < 0x20 || c > 0x7e) return "has a character that is not printable ASCII";
        if (is_name && c == ',') return "has a comma";
    }
    return NULL;
}

int blog_begin(blog_writer *w, FILE *f, int ncols, const char *const *names,
               const char *const *units, char *err, size_t errlen)
{
    memset(w, 0, sizeof *w);
    w->f = f;
    w->ncols = ncols;
    if (ncols < 1 || ncols > BLOG_MAX_COLS)
        return fail(err, errlen, "binary log: %d columns, outside 1..%d", ncols, BLOG_MAX_COLS);
    size_t used = 0;
    for (int c = 0; c < ncols; c++) {
        const char *u = units && units[c] ? units[c] : "";
        const char *why = bad_text(names[c], 1);
        if (!why) why = bad_text(u, 0);
        if (why) return fail(err, errlen, "binary log: column %d's name or unit %s", c + 1, why);
        used += strlen(names[c]) + 1 + strlen(u) + 1;
    }
    size_t names_len = (used + 7) & ~(size_t)7;
    if (names_len > (size_t)BLOG_MAX_NAMES)
        return fail(err, errlen, "binary log: names block of %zu bytes, more than %ld", names_len,
                    BLOG_MAX_NAMES);
    unsigned char h[BLOG_HEADER_LEN] = {0};
    memcpy(h, BLOG_MAGIC, BLOG_MAGIC_LEN);
    put_u32(h + 8, BLOG_VERSION);
    put_u32(h + 12, 0);
    put_u32(h + 16, (uint32_t)ncols);
    put_u32(h + 20, (uint32_t)names_len);
    put_u64(h + 24, 0);
    int bad = fwrite(h, 1, sizeof h, f) != sizeof h;
    for (int c = 0; c < ncols && !bad; c++) {
        const char *u = units && units[c] ? units[c] : "";
        bad |= fwrite(names[c], 1, strlen(names[c]) + 1, f) != strlen(names[c]) + 1;
        bad |= fwrite(u, 1, strlen(u) + 1, f) != strlen(u) + 1;
    }
    static const unsigned char zeros[8] = {0};
    if (!bad && names_len > used) bad = fwrite(zeros, 1, names_len - used, f) != names_len - used;
    if (bad) return fail(err, errlen, "binary log: cannot write the header: %s", strerror(errno));
    return 0;
}

void blog_row(blog_writer *w, const double *v)
{
    size_t n = (size_t)w->ncols;
    int bad;
    if (host_le()) {
        bad = fwrite(v, sizeof *v, n, w->f) != n;
    } else {
        unsigned char b[8];
        bad = 0;
        for (size_t c = 0; c < n && !bad; c++) {
            uint64_t u;
            memcpy(&u, &v[c], 8);
            put_u64(b, u);
            bad = fwrite(b, 1, 8, w->f) != 8;
        }
    }
    if (bad && !w->failed) {
        w->failed = 1;
        w->err_no = errno;
    }
    w->nrows++;
}

int blog_finish(blog_writer *w, int complete, char *err, size_t errlen)
{
    if (w->failed)
        return fail(err, errlen, "binary log: cannot write row %llu: %s",
                    (unsigned long long)w->nrows, strerror(w->err_no));
    unsigned char b[4], n[8];
    put_u32(b, complete ? BLOG_FLAG_COMPLETE : 0u);
    put_u64(n, w->nrows);
    if (fflush(w->f) || fseek(w->f, 12, SEEK_SET) || fwrite(b, 1, 4, w->f) != 4 ||
        fseek(w->f, 24, SEEK_SET) || fwrite(n, 1, 8, w->f) != 8 || fseek(w->f, 0, SEEK_END) ||
        fflush(w->f))
        return fail(err, errlen, "binary log: cannot write the row count: %s", strerror(errno));
    return 0;
}

/* ---- reader ---- */

int blog_is_binary(const void *buf, size_t len)
{
    return len >= BLOG_MAGIC_LEN && memcmp(buf, BLOG_MAGIC, BLOG_MAGIC_LEN) == 0;
}

void blog_close(blog_reader *r)
{
    if (r->own && r->f) fclose(r->f);
    free(r->names_block);
    free((void *)r->names);
    free((void *)r->units);
    memset(r, 0, sizeof *r);
}

int blog_open_stream(blog_reader *r, FILE *f, const char *path, uint64_t size, char err[BLOG_ERR_LEN])
{
    memset(r, 0, sizeof *r);
    r->f = f;
    r->path = path;
    unsigned char h[BLOG_HEADER_LEN];
    size_t got = size < BLOG_HEADER_LEN ? (size_t)size : BLOG_HEADER_LEN;
    if (fread(h, 1, got, f) != got)
        return fail(err, BLOG_ERR_LEN, "%s: read error: %s", path, strerror(errno));
    if (!blog_is_binary(h, got))
        return fail(err, BLOG_ERR_LEN, "%s: not a binary log (its first 8 bytes are not the magic "
                    "\\x89SNKLOG\\n)", path);
    if (size < BLOG_HEADER_LEN)
        return fail(err, BLOG_ERR_LEN, "%s: %llu bytes, shorter than the %d-byte header (truncated "
                    "file?)", path, (unsigned long long)size, BLOG_HEADER_LEN);
    r->version = get_u32(h + 8);
    r->flags = get_u32(h + 12);
    uint32_t ncols = get_u32(h + 16), names_len = get_u32(h + 20);
    r->nrows = get_u64(h + 24);
    if (r->version != BLOG_VERSION)
        return fail(err, BLOG_ERR_LEN, "%s: format version %u, this reader knows version %u", path,
                    r->version, BLOG_VERSION);
    if (ncols < 1 || ncols > BLOG_MAX_COLS)
        return fail(err, BLOG_ERR_LEN, "%s: header declares %u columns, outside 1..%d", path, ncols,
                    BLOG_MAX_COLS);
    if (names_len % 8 || names_len > (uint32_t)BLOG_MAX_NAMES || names_len < 3 * ncols)
        return fail(err, BLOG_ERR_LEN, "%s: header declares a names block of %u bytes (want a multiple "
                    "of 8, at least 3 per column, at most %ld)", path, names_len, BLOG_MAX_NAMES);
    if (names_len > size - BLOG_HEADER_LEN)
        return fail(err, BLOG_ERR_LEN, "%s: %llu bytes, shorter than its %u-byte names block "
                    "(truncated file?)", path, (unsigned long long)size, names_len);
    uint64_t rowlen = 8ull * ncols, body = size - BLOG_HEADER_LEN - names_len;
    if (body % rowlen)
        return fail(err, BLOG_ERR_LEN, "%s: %llu bytes of rows is not a whole number of %u-column "
                    "rows (truncated file?)", path, (unsigned long long)body, ncols);
    if (r->nrows != body / rowlen)
        return fail(err, BLOG_ERR_LEN, "%s: header declares %llu rows, the file holds %llu "
                    "(truncated or damaged file?)", path, (unsigned long long)r->nrows,
                    (unsigned long long)(body / rowlen));
    r->ncols = (int)ncols;
    r->names_block = malloc(names_len + 1);
    r->names = calloc(ncols, sizeof *r->names);
    r->units = calloc(ncols, sizeof *r->units);
    if (!r->names_block || !r->names || !r->units)
        return fail(err, BLOG_ERR_LEN, "%s: out of memory", path);
    if (fread(r->names_block, 1, names_len, f) != names_len)
        return fail(err, BLOG_ERR_LEN, "%s: names block: read error (truncated file?)", path);
    r->names_block[names_len] = 0;
    size_t p = 0;
    for (uint32_t c = 0; c < ncols; c++)
        for (int k = 0; k < 2; k++) {
            const char *s = r->names_block + p;
            size_t n = strnlen(s, names_len - p);
            if (p + n >= names_len)
                return fail(err, BLOG_ERR_LEN, "%s: names block: column %u's %s runs past its end",
                            path, c + 1, k ? "unit" : "name");
            const char *why = bad_text(s, !k);
            if (why)
                return fail(err, BLOG_ERR_LEN, "%s: names block: column %u's %s %s", path, c + 1,
                            k ? "unit" : "name", why);
            (k ? r->units : r->names)[c] = s;
            p += n + 1;
        }
    if (names_len - p >= 8)
        return fail(err, BLOG_ERR_LEN, "%s: names block: %zu bytes past the last unit (at most 7 of "
                    "padding)", path, names_len - p);
    for (; p < names_len; p++)
        if (r->names_block[p])
            return fail(err, BLOG_ERR_LEN, "%s: names block: padding is not zero", path);
    for (uint32_t c = 1; c < ncols; c++)
        for (uint32_t d = 0; d < c; d++)
            if (strcmp(r->names[c], r->names[d]) == 0)
                return fail(err, BLOG_ERR_LEN, "%s: names block: column '%s' appears twice", path,
                            r->names[c]);
    return 0;
}

int blog_open(blog_reader *r, const char *path, char err[BLOG_ERR_LEN])
{
    memset(r, 0, sizeof *r);
    FILE *f = fopen(path, "rb");
    if (!f) return fail(err, BLOG_ERR_LEN, "%s: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) || !S_ISREG(st.st_mode)) {
        fclose(f);
        return fail(err, BLOG_ERR_LEN, "%s: not a regular file", path);
    }
    int rc = blog_open_stream(r, f, path, (uint64_t)st.st_size, err);
    r->f = f;
    r->own = 1;
    if (rc) blog_close(r);
    return rc;
}

static void swap_rows(double *v, size_t n)
{
    if (host_le()) return;
    for (size_t i = 0; i < n; i++) {
        unsigned char b[8];
        memcpy(b, &v[i], 8);
        uint64_t u = get_u64(b);
        memcpy(&v[i], &u, 8);
    }
}

long blog_read_rows(blog_reader *r, double *v, long max, char err[BLOG_ERR_LEN])
{
    uint64_t left = r->nrows - r->row;
    size_t want = (uint64_t)max < left ? (size_t)max : (size_t)left;
    if (want == 0) return 0;
    size_t got = fread(v, 8 * (size_t)r->ncols, want, r->f);
    if (got != want)
        return fail(err, BLOG_ERR_LEN, "%s: row %llu: %s (the file shrank while read?)", r->path,
                    (unsigned long long)(r->row + got + 1), ferror(r->f) ? strerror(errno) : "truncated");
    swap_rows(v, got * (size_t)r->ncols);
    r->row += got;
    return (long)got;
}

int blog_read_row(blog_reader *r, double *v, char err[BLOG_ERR_LEN])
{
    long n = blog_read_rows(r, v, 1, err);
    return n < 0 ? -1 : (int)n;
}
