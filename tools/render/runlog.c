/* Reading log.csv and summary.json (docs/logs.md) into memory for the figures. */
#include "runlog.h"

#include "binlog.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdint.h>
#include <sys/stat.h>
#include <unistd.h>

static void seterr(char err[RL_ERR_LEN], const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void seterr(char err[RL_ERR_LEN], const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, RL_ERR_LEN, fmt, ap);
    va_end(ap);
}

/* Reads a whole file (at most RL_MAX_FILE_BYTES) into a NUL-terminated buffer. */
static char *slurp(const char *path, size_t *len, char err[RL_ERR_LEN])
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        seterr(err, "%s: %s", path, strerror(errno));
        return NULL;
    }
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap + 1);
    for (;;) {
        if (!buf) {
            seterr(err, "%s: out of memory", path);
            fclose(f);
            return NULL;
        }
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (n < cap)
            break;
        if (cap >= (size_t)RL_MAX_FILE_BYTES) {
            seterr(err, "%s: larger than %ld bytes, the limit of a log", path, RL_MAX_FILE_BYTES);
            fclose(f);
            free(buf);
            return NULL;
        }
        cap *= 2;
        char *nb = realloc(buf, cap + 1);
        if (!nb)
            free(buf);
        buf = nb;
    }
    if (ferror(f)) {
        seterr(err, "%s: read error: %s", path, strerror(errno));
        fclose(f);
        free(buf);
        return NULL;
    }
    fclose(f);
    buf[n] = 0;
    *len = n;
    return buf;
}

void rl_table_free(rl_table *t)
{
    if (t->names)
        for (int i = 0; i < t->ncols; i++)
            free(t->names[i]);
    free(t->names);
    free(t->v);
    free(t->path);
    memset(t, 0, sizeof *t);
}

int rl_col(const rl_table *t, const char *name)
{
    for (int i = 0; i < t->ncols; i++)
        if (strcmp(t->names[i], name) == 0)
            return i;
    return -1;
}

/* Parses buf[len] (NUL at buf[len], modified in place, freed here). */
static int table_parse_owned(rl_table *t, const char *path, char *buf, size_t len, char err[RL_ERR_LEN])
{
    memset(t, 0, sizeof *t);
    t->path = strdup(path);
    if (len == 0) {
        seterr(err, "%s:1: empty file, expected a header line", path);
        goto fail;
    }
    if (len > (size_t)RL_MAX_FILE_BYTES) {
        seterr(err, "%s: larger than %ld bytes, the limit of a log", path, RL_MAX_FILE_BYTES);
        goto fail;
    }
    if (memchr(buf, 0, len)) {
        size_t line = 1;
        for (const char *p = buf; *p; p++)
            line += *p == '\n';
        seterr(err, "%s:%zu: NUL byte in text (binary or damaged file?)", path, line);
        goto fail;
    }
    if (buf[len - 1] != '\n') {
        size_t line = 1;
        for (size_t i = 0; i < len; i++)
            line += buf[i] == '\n';
        seterr(err, "%s:%zu: last line has no newline (truncated file?)", path, line);
        goto fail;
    }
    /* Header: its columns are counted first, so a huge header costs one pass. */
    char *p = buf;
    char *eol = strchr(p, '\n');
    *eol = 0;
    if (eol > p && eol[-1] == '\r')
        eol[-1] = 0;
    long ncomma = 0;
    for (const char *q = p; *q; q++)
        ncomma += *q == ',';
    if (ncomma + 1 > RL_MAX_COLS) {
        seterr(err, "%s:1: %ld columns, more than the limit of %d", path, ncomma + 1, RL_MAX_COLS);
        goto fail;
    }
    t->names = calloc((size_t)ncomma + 1, sizeof *t->names);
    if (!t->names) {
        seterr(err, "%s: out of memory", path);
        goto fail;
    }
    for (char *s = p;;) {
        char *c = strchr(s, ',');
        if (c)
            *c = 0;
        if (*s == 0) {
            seterr(err, "%s:1: empty column name (column %d)", path, t->ncols + 1);
            goto fail;
        }
        for (int i = 0; i < t->ncols; i++)
            if (strcmp(t->names[i], s) == 0) {
                seterr(err, "%s:1: column '%.100s' appears twice", path, s);
                goto fail;
            }
        t->names[t->ncols++] = strdup(s);
        if (!c)
            break;
        s = c + 1;
    }
    p = eol + 1;
    /* Rows: a row has at least 2 bytes a column (a digit and a comma or the newline), which
     * bounds the table by the file's size; lines are counted so it is allocated once. */
    size_t nlines = 0, rest = len - (size_t)(p - buf);
    for (char *q = p; *q; q++)
        nlines += *q == '\n';
    size_t maxrows = rest / (2 * (size_t)t->ncols);
    if (nlines > maxrows)
        nlines = maxrows;
    nlines++; /* room for one more: a row beyond the bound is short, and fails below */
    t->v = malloc(nlines * (size_t)t->ncols * sizeof *t->v);
    if (!t->v) {
        seterr(err, "%s: out of memory for %zu rows", path, nlines);
        goto fail;
    }
    size_t line = 1;
    while (*p) {
        line++;
        eol = strchr(p, '\n');
        *eol = 0;
        if (eol > p && eol[-1] == '\r')
            eol[-1] = 0;
        if (*p == 0) {
            seterr(err, "%s:%zu: empty line", path, line);
            goto fail;
        }
        if (t->nrows == nlines) { /* unreachable: see the bound above */
            seterr(err, "%s:%zu: line too short for %d fields", path, line, t->ncols);
            goto fail;
        }
        double *row = t->v + t->nrows * (size_t)t->ncols;
        char *s = p;
        for (int c = 0; c < t->ncols; c++) {
            char *end;
            errno = 0;
            row[c] = strtod(s, &end);
            if (end == s || (*end != ',' && *end != 0)) {
                seterr(err, "%s:%zu: column '%.100s': not a number", path, line, t->names[c]);
                goto fail;
            }
            if (*end == 0 && c + 1 < t->ncols) {
                seterr(err, "%s:%zu: %d fields, the header has %d (truncated line?)", path, line, c + 1,
                       t->ncols);
                goto fail;
            }
            if (*end == ',' && c + 1 == t->ncols) {
                seterr(err, "%s:%zu: more fields than the header's %d", path, line, t->ncols);
                goto fail;
            }
            s = end + 1;
        }
        t->nrows++;
        p = eol + 1;
    }
    free(buf);
    return 0;
fail:
    free(buf);
    rl_table_free(t);
    return -1;
}

const char *rl_where(const rl_table *t, long k, char buf[RL_WHERE_LEN])
{
    if (!t->binary)
        snprintf(buf, RL_WHERE_LEN, "%.500s:%ld", t->path ? t->path : "?", k + 2);
    else if (k < 0)
        snprintf(buf, RL_WHERE_LEN, "%.500s: header", t->path ? t->path : "?");
    else
        snprintf(buf, RL_WHERE_LEN, "%.500s: row %ld", t->path ? t->path : "?", k + 1);
    return buf;
}

const char *rl_log_in_dir(const char *dir, char *buf, size_t len)
{
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        return NULL;
    snprintf(buf, len, "%s/log.csv", dir);
    if (access(buf, F_OK) != 0) {
        char bin[4200];
        snprintf(bin, sizeof bin, "%s/log.bin", dir);
        if (access(bin, F_OK) == 0)
            snprintf(buf, len, "%s", bin);
    }
    return buf;
}

/* A binary log (docs/logs.md) from an open stream of size bytes into t. */
static int table_read_binary(rl_table *t, const char *path, FILE *f, uint64_t size, char err[RL_ERR_LEN])
{
    memset(t, 0, sizeof *t);
    t->path = strdup(path);
    t->binary = 1;
    blog_reader br;
    char e[BLOG_ERR_LEN];
    if (blog_open_stream(&br, f, path, size, e)) {
        seterr(err, "%s", e);
        blog_close(&br);
        rl_table_free(t);
        return -1;
    }
    if (br.ncols > RL_MAX_COLS || br.nrows > (uint64_t)RL_MAX_FILE_BYTES / (8u * (uint64_t)br.ncols)) {
        seterr(err, "%s: header: %llu rows of %d columns, more than the limit of %ld bytes of values", path,
               (unsigned long long)br.nrows, br.ncols, RL_MAX_FILE_BYTES);
        goto fail;
    }
    t->names = calloc((size_t)br.ncols, sizeof *t->names);
    t->v = malloc((br.nrows ? (size_t)br.nrows : 1) * (size_t)br.ncols * sizeof *t->v);
    if (!t->names || !t->v) {
        seterr(err, "%s: out of memory for %llu rows", path, (unsigned long long)br.nrows);
        goto fail;
    }
    for (int c = 0; c < br.ncols; c++) {
        if (!(t->names[c] = strdup(br.names[c]))) {
            seterr(err, "%s: out of memory", path);
            goto fail;
        }
        t->ncols = c + 1;
    }
    if (blog_read_rows(&br, t->v, (long)br.nrows, e) != (long)br.nrows) {
        seterr(err, "%s", e);
        goto fail;
    }
    t->nrows = (size_t)br.nrows;
    blog_close(&br);
    return 0;
fail:
    blog_close(&br);
    rl_table_free(t);
    return -1;
}

int rl_table_read(rl_table *t, const char *path, char err[RL_ERR_LEN])
{
    memset(t, 0, sizeof *t);
    FILE *f = fopen(path, "rb");
    if (f) {
        unsigned char head[BLOG_MAGIC_LEN];
        size_t got = fread(head, 1, sizeof head, f);
        struct stat st;
        if (blog_is_binary(head, got) && fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode)) {
            rewind(f);
            int rc = table_read_binary(t, path, f, (uint64_t)st.st_size, err);
            fclose(f);
            return rc;
        }
        fclose(f);
    }
    size_t len;
    char *buf = slurp(path, &len, err);
    if (!buf)
        return -1;
    return table_parse_owned(t, path, buf, len, err);
}

int rl_table_parse(rl_table *t, const char *path, const char *buf, size_t len, char err[RL_ERR_LEN])
{
    memset(t, 0, sizeof *t);
    if (blog_is_binary(buf, len)) {
        FILE *f = fmemopen((void *)(uintptr_t)buf, len, "rb");
        if (!f) {
            seterr(err, "%s: cannot read from memory: %s", path, strerror(errno));
            return -1;
        }
        int rc = table_read_binary(t, path, f, len, err);
        fclose(f);
        return rc;
    }
    char *copy = malloc(len + 1);
    if (!copy) {
        seterr(err, "%s: out of memory", path);
        return -1;
    }
    memcpy(copy, buf, len);
    copy[len] = 0;
    return table_parse_owned(t, path, copy, len, err);
}

/* ---- summary.json ---- */

static int json_num(json_t *v, double *out)
{
    if (!json_is_number(v))
        return -1;
    *out = json_number_value(v);
    return isfinite(*out) ? 0 : -1;
}

/* Reads [[a, b(, c)], ...] with `width` numbers per entry into a new array. */
static int json_tuples(json_t *arr, int width, double **out, int *count, const char *file, const char *key,
                       char err[RL_ERR_LEN])
{
    *out = NULL;
    *count = 0;
    if (!arr || json_is_null(arr))
        return 0;
    if (!json_is_array(arr)) {
        seterr(err, "%s: %s: expected an array", file, key);
        return -1;
    }
    size_t n = json_array_size(arr);
    if (n > RL_MAX_ENTRIES) {
        seterr(err, "%s: %s: %zu entries, more than the limit of %d", file, key, n, RL_MAX_ENTRIES);
        return -1;
    }
    double *v = calloc(n ? n * (size_t)width : 1, sizeof *v);
    if (!v) {
        seterr(err, "%s: %s: out of memory", file, key);
        return -1;
    }
    for (size_t i = 0; i < n; i++) {
        json_t *e = json_array_get(arr, i);
        if (!json_is_array(e) || (int)json_array_size(e) < width) {
            seterr(err, "%s: %s[%zu]: expected an array of %d numbers", file, key, i, width);
            free(v);
            return -1;
        }
        for (int j = 0; j < width; j++)
            if (json_num(json_array_get(e, (size_t)j), &v[i * (size_t)width + (size_t)j])) {
                seterr(err, "%s: %s[%zu][%d]: not a finite number", file, key, i, j);
                free(v);
                return -1;
            } else if (fabs(v[i * (size_t)width + (size_t)j]) > RL_MAX_COORD) {
                seterr(err, "%s: %s[%zu][%d]: %g is beyond +-%g m", file, key, i, j, v[i * (size_t)width + (size_t)j],
                       RL_MAX_COORD);
                free(v);
                return -1;
            }
    }
    *out = v;
    *count = (int)n;
    return 0;
}

static void free_history(rl_run *r)
{
    for (int i = 0; i < r->nmaps; i++) {
        free(r->maps[i].est);
        free(r->maps[i].gauss);
    }
    free(r->maps);
    r->maps = NULL;
    r->nmaps = 0;
}

/* nav.map_history: [[t, [[x, y, r, sigma], ...]], ...], times non-decreasing. */
static int load_history(rl_run *r, json_t *a, const char *path, char err[RL_ERR_LEN])
{
    free_history(r);
    if (!a || json_is_null(a))
        return 0;
    if (!json_is_array(a)) {
        seterr(err, "%s: nav.map_history: expected an array", path);
        return -1;
    }
    size_t n = json_array_size(a);
    if (n == 0)
        return 0;
    if (n > RL_MAX_HISTORY) {
        seterr(err, "%s: nav.map_history: %zu entries, more than the limit of %d", path, n, RL_MAX_HISTORY);
        return -1;
    }
    r->maps = calloc(n, sizeof *r->maps);
    if (!r->maps) {
        seterr(err, "%s: nav.map_history: out of memory", path);
        return -1;
    }
    for (size_t i = 0; i < n; i++) {
        json_t *e = json_array_get(a, i);
        char key[64];
        snprintf(key, sizeof key, "nav.map_history[%zu]", i);
        rl_map *m = &r->maps[i];
        r->nmaps = (int)i + 1;
        if (!json_is_array(e) || json_array_size(e) != 2 || json_num(json_array_get(e, 0), &m->t)) {
            seterr(err, "%s: %s: expected [t, [[x, y, r, sigma], ...]]", path, key);
            goto bad;
        }
        if (fabs(m->t) > RL_MAX_TIME) {
            seterr(err, "%s: %s[0]: time %g is beyond +-%g s", path, key, m->t, RL_MAX_TIME);
            goto bad;
        }
        if (i > 0 && m->t < r->maps[i - 1].t) {
            seterr(err, "%s: %s[0]: time goes back (%g after %g)", path, key, m->t, r->maps[i - 1].t);
            goto bad;
        }
        double *v;
        char key2[80];
        snprintf(key2, sizeof key2, "%s[1]", key);
        int nc;
        if (json_tuples(json_array_get(e, 1), 4, &v, &nc, path, key2, err))
            goto bad;
        m->nest = m->ngauss = nc;
        m->est = malloc((nc ? (size_t)nc : 1) * sizeof *m->est);
        m->gauss = malloc((nc ? (size_t)nc : 1) * sizeof *m->gauss);
        for (int j = 0; j < nc; j++) {
            const double *c = v + 4 * j;
            if (c[2] < 0 || c[3] < RL_MIN_SIGMA) {
                seterr(err, "%s: %s[%d]: radius must be >= 0 and sigma at least %g m", path, key2, j, RL_MIN_SIGMA);
                free(v);
                goto bad;
            }
            m->est[j] = (rl_circle){c[0], c[1], c[2]};
            m->gauss[j][0] = c[0], m->gauss[j][1] = c[1], m->gauss[j][2] = c[3];
        }
        free(v);
    }
    return 0;
bad:
    free_history(r);
    return -1;
}

int rl_run_load_summary(rl_run *r, const char *path, int required, char err[RL_ERR_LEN])
{
    struct stat st;
    if (!required && stat(path, &st) != 0 && errno == ENOENT)
        return 0;
    size_t len;
    char *buf = slurp(path, &len, err);
    if (!buf)
        return -1;
    int rc = rl_run_parse_summary(r, path, buf, len, err);
    free(buf);
    return rc;
}

int rl_run_parse_summary(rl_run *r, const char *path, const char *buf, size_t len, char err[RL_ERR_LEN])
{
    json_error_t je;
    json_t *root = json_loadb(buf, len, 0, &je);
    if (!root) {
        seterr(err, "%s:%d: %s", path, je.line, je.text);
        return -1;
    }
    int rc = -1;
    if (!json_is_object(root)) {
        seterr(err, "%s:1: expected a JSON object", path);
        goto out;
    }
    json_t *sc = json_object_get(root, "scenario");
    if (json_is_string(sc))
        snprintf(r->scenario, sizeof r->scenario, "%s", json_string_value(sc));
    json_t *robot = json_object_get(json_object_get(root, "settings"), "robot");
    if (robot) {
        json_t *v;
        if ((v = json_object_get(robot, "links"))) {
            if (!json_is_integer(v) || json_integer_value(v) < 1 || json_integer_value(v) > RL_MAX_LINKS) {
                seterr(err, "%s: settings.robot.links: expected an integer 1..%d", path, RL_MAX_LINKS);
                goto out;
            }
            r->nlinks = (int)json_integer_value(v);
        }
        if ((v = json_object_get(robot, "link_length")) &&
            (json_num(v, &r->link_length) || !(r->link_length >= RL_MIN_LINK && r->link_length <= RL_MAX_LINK))) {
            seterr(err, "%s: settings.robot.link_length: expected a positive number (m), %g..%g", path, RL_MIN_LINK,
                   RL_MAX_LINK);
            goto out;
        }
        if ((v = json_object_get(robot, "link_width")) &&
            (json_num(v, &r->link_width) || !(r->link_width >= RL_MIN_LINK && r->link_width <= RL_MAX_LINK))) {
            seterr(err, "%s: settings.robot.link_width: expected a positive number (m), %g..%g", path, RL_MIN_LINK,
                   RL_MAX_LINK);
            goto out;
        }
    }
    json_t *nav = json_object_get(root, "nav");
    if (!nav && json_object_get(root, "waypoints"))
        nav = root; /* snake-nav's nav.json: the navigation section on its own */
    if (nav && !json_is_null(nav)) {
        if (!json_is_object(nav)) {
            seterr(err, "%s: nav: expected an object", path);
            goto out;
        }
        double *tmp;
        if (json_tuples(json_object_get(nav, "waypoints"), 2, &tmp, &r->nwaypoints, path, "nav.waypoints", err))
            goto out;
        r->waypoints = (double(*)[2])tmp;
        json_t *v = json_object_get(nav, "proximity");
        if (v && (json_num(v, &r->proximity) || r->proximity < 0 || r->proximity > RL_MAX_COORD)) {
            seterr(err, "%s: nav.proximity: expected a number (m), 0..%g", path, RL_MAX_COORD);
            goto out;
        }
        if (json_tuples(json_object_get(nav, "obstacles_true"), 3, &tmp, &r->nobs_true, path,
                        "nav.obstacles_true", err))
            goto out;
        r->obs_true = (rl_circle *)(void *)tmp;
        for (int i = 0; i < r->nobs_true; i++)
            if (r->obs_true[i].r < 0) {
                seterr(err, "%s: nav.obstacles_true[%d][2]: radius must be >= 0", path, i);
                goto out;
            }
        if (json_tuples(json_object_get(nav, "obstacles_est"), 3, &tmp, &r->nobs_est, path, "nav.obstacles_est",
                        err))
            goto out;
        r->obs_est = (rl_circle *)(void *)tmp;
        for (int i = 0; i < r->nobs_est; i++)
            if (r->obs_est[i].r < 0) {
                seterr(err, "%s: nav.obstacles_est[%d][2]: radius must be >= 0", path, i);
                goto out;
            }
        json_t *ptem = json_object_get(nav, "ptem");
        if (ptem && !json_is_null(ptem)) {
            if (!json_is_object(ptem)) {
                seterr(err, "%s: nav.ptem: expected an object", path);
                goto out;
            }
            if (json_tuples(json_object_get(ptem, "gaussians"), 3, &tmp, &r->ngauss, path, "nav.ptem.gaussians",
                            err))
                goto out;
            r->gauss = (double(*)[3])tmp;
            for (int i = 0; i < r->ngauss; i++)
                if (r->gauss[i][2] < RL_MIN_SIGMA) {
                    seterr(err, "%s: nav.ptem.gaussians[%d][2]: sigma must be at least %g m", path, i, RL_MIN_SIGMA);
                    goto out;
                }
            v = json_object_get(ptem, "threshold");
            if (v && json_num(v, &r->ptem_threshold)) {
                seterr(err, "%s: nav.ptem.threshold: expected a number", path);
                goto out;
            }
        }
    }
    if (nav && !json_is_null(nav) && load_history(r, json_object_get(nav, "map_history"), path, err))
        goto out;
    rc = 0;
out:
    json_decref(root);
    return rc;
}

int rl_run_map_index(const rl_run *r, double time)
{
    if (r->nmaps == 0)
        return -2;
    int lo = 0, hi = r->nmaps; /* first state later than time */
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (r->maps[mid].t <= time + RL_MAP_TIME_EPS)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo - 1;
}

void rl_run_map_at(const rl_run *r, double time, rl_map *m)
{
    int k = rl_run_map_index(r, time);
    if (k >= 0) {
        *m = r->maps[k];
    } else if (k == -1) {
        m->t = time, m->nest = m->ngauss = 0, m->est = NULL, m->gauss = NULL;
    } else {
        m->t = time;
        m->nest = r->nobs_est, m->est = r->obs_est;
        m->ngauss = r->ngauss, m->gauss = r->gauss;
    }
}

void rl_run_free(rl_run *r)
{
    free(r->t);
    free(r->x);
    free(r->y);
    free(r->theta);
    free(r->com_x);
    free(r->com_y);
    free(r->target_x);
    free(r->target_y);
    free(r->waypoints);
    free(r->obs_true);
    free(r->obs_est);
    free(r->gauss);
    free_history(r);
    memset(r, 0, sizeof *r);
}

static double *column_copy(const rl_table *t, int c)
{
    double *v = malloc((t->nrows ? t->nrows : 1) * sizeof *v);
    if (!v)
        return NULL;
    for (size_t k = 0; k < t->nrows; k++)
        v[k] = t->v[k * (size_t)t->ncols + (size_t)c];
    return v;
}

static int column_copies(rl_run *r, const rl_table *tb, const int col[5], int tx, int ty)
{
    r->t = column_copy(tb, col[0]);
    r->x = column_copy(tb, col[1]);
    r->y = column_copy(tb, col[2]);
    r->com_x = column_copy(tb, col[3]);
    r->com_y = column_copy(tb, col[4]);
    if (tx >= 0 && ty >= 0) {
        r->target_x = column_copy(tb, tx);
        r->target_y = column_copy(tb, ty);
        if (!r->target_x || !r->target_y)
            return -1;
    }
    r->theta = malloc(r->n * (size_t)r->nlinks * sizeof *r->theta);
    return r->t && r->x && r->y && r->com_x && r->com_y && r->theta ? 0 : -1;
}

/* The run's part of a log table (the summary already in r); frees tb. */
static int run_from_table(rl_run *r, rl_table *tb, const char *log_path, char err[RL_ERR_LEN])
{
    static const char *const needed[] = {"t", "x", "y", "com_x", "com_y"};
    char wb[RL_WHERE_LEN];
    int col[5];
    for (int i = 0; i < 5; i++)
        if ((col[i] = rl_col(tb, needed[i])) < 0) {
            seterr(err, "%s: no column '%s'", rl_where(tb, -1, wb), needed[i]);
            goto fail;
        }
    int nth = 0;
    char name[32];
    for (;; nth++) {
        snprintf(name, sizeof name, "theta%d", nth + 1);
        if (rl_col(tb, name) < 0)
            break;
        if (nth == RL_MAX_LINKS) {
            seterr(err, "%s: more than %d theta columns (links), the limit", rl_where(tb, -1, wb), RL_MAX_LINKS);
            goto fail;
        }
    }
    if (nth == 0) {
        seterr(err, "%s: no column 'theta1'", rl_where(tb, -1, wb));
        goto fail;
    }
    if (r->nlinks && r->nlinks != nth) {
        seterr(err, "%s: %d theta columns but summary.json settings.robot.links is %d", rl_where(tb, -1, wb), nth,
               r->nlinks);
        goto fail;
    }
    r->nlinks = nth;
    if (tb->nrows == 0) {
        seterr(err, "%s: no data rows", rl_where(tb, 0, wb));
        goto fail;
    }
    r->n = tb->nrows;
    int tx = rl_col(tb, "target_x"), ty = rl_col(tb, "target_y");
    if (column_copies(r, tb, col, tx, ty)) {
        seterr(err, "%s: out of memory for %zu rows", log_path, r->n);
        goto fail;
    }
    int *thc = malloc((size_t)nth * sizeof *thc);
    if (!thc) {
        seterr(err, "%s: out of memory", log_path);
        goto fail;
    }
    for (int i = 0; i < nth; i++) {
        snprintf(name, sizeof name, "theta%d", i + 1);
        thc[i] = rl_col(tb, name);
        for (size_t k = 0; k < r->n; k++)
            r->theta[k * (size_t)nth + (size_t)i] = tb->v[k * (size_t)tb->ncols + (size_t)thc[i]];
    }
    /* The figures need finite poses within the limits and a time that does not run back.
     * Columns the figures do not use may hold anything (NaN for a quantity not logged). */
    const int pos[6] = {col[1], col[2], col[3], col[4], tx, ty};
    for (size_t k = 0; k < r->n; k++) {
        const double *row = tb->v + k * (size_t)tb->ncols;
        for (int c = -1; c < 6 + nth; c++) {
            int ci = c < 0 ? col[0] : c < 6 ? pos[c] : thc[c - 6];
            if (ci < 0)
                continue;
            double v = row[ci], lim = c < 0 ? RL_MAX_TIME : c < 6 ? RL_MAX_COORD : RL_MAX_ANGLE;
            const char *unit = c < 0 ? "s" : c < 6 ? "m" : "rad";
            if (!isfinite(v)) {
                seterr(err, "%s: column '%s': not finite", rl_where(tb, (long)k, wb), tb->names[ci]);
                free(thc);
                goto fail;
            }
            if (fabs(v) > lim) {
                seterr(err, "%s: column '%s': %g is beyond +-%g %s", rl_where(tb, (long)k, wb), tb->names[ci], v, lim,
                       unit);
                free(thc);
                goto fail;
            }
        }
        if (k > 0 && r->t[k] < r->t[k - 1]) {
            seterr(err, "%s: column 't': time goes backwards", rl_where(tb, (long)k, wb));
            free(thc);
            goto fail;
        }
    }
    free(thc);
    rl_table_free(tb);
    return 0;
fail:
    rl_table_free(tb);
    return -1;
}

static void run_defaults(rl_run *r)
{
    memset(r, 0, sizeof *r);
    r->link_length = RL_DEFAULT_LINK_LENGTH;
    r->link_width = RL_DEFAULT_LINK_WIDTH;
}

int rl_run_load_csv(rl_run *r, const char *log_path, const char *summary_path, char err[RL_ERR_LEN])
{
    run_defaults(r);
    char sumbuf[4096];
    int required = summary_path != NULL;
    if (!summary_path) {
        const char *slash = strrchr(log_path, '/');
        int dirlen = slash ? (int)(slash - log_path + 1) : 0;
        snprintf(sumbuf, sizeof sumbuf, "%.*ssummary.json", dirlen, log_path);
        summary_path = sumbuf;
    }
    if (rl_run_load_summary(r, summary_path, required, err))
        goto fail;
    rl_table tb;
    if (rl_table_read(&tb, log_path, err) || run_from_table(r, &tb, log_path, err))
        goto fail;
    return 0;
fail:
    rl_run_free(r);
    return -1;
}

int rl_run_parse_csv(rl_run *r, const char *log_path, const char *buf, size_t len, const char *summary_path,
                     char err[RL_ERR_LEN])
{
    run_defaults(r);
    if (summary_path && rl_run_load_summary(r, summary_path, 1, err))
        goto fail;
    rl_table tb;
    if (rl_table_parse(&tb, log_path, buf, len, err) || run_from_table(r, &tb, log_path, err))
        goto fail;
    return 0;
fail:
    rl_run_free(r);
    return -1;
}

size_t rl_run_index_at(const rl_run *r, double time)
{
    if (r->n == 0 || time <= r->t[0])
        return 0;
    size_t lo = 0, hi = r->n - 1;
    if (time >= r->t[hi])
        return hi;
    while (hi - lo > 1) { /* invariant: t[lo] <= time < t[hi] */
        size_t mid = lo + (hi - lo) / 2;
        if (r->t[mid] <= time)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

void rl_run_link_pose(const rl_run *r, size_t k, int i, double *cx, double *cy, double *angle)
{
    /* Links are chained from the tail tip P1: P_{j+1} = P_j + 2l [cos theta_j, sin theta_j]. */
    const double *th = r->theta + k * (size_t)r->nlinks;
    double px = r->x[k], py = r->y[k];
    for (int j = 0; j < i; j++) {
        px += r->link_length * cos(th[j]);
        py += r->link_length * sin(th[j]);
    }
    *cx = px + 0.5 * r->link_length * cos(th[i]);
    *cy = py + 0.5 * r->link_length * sin(th[i]);
    *angle = th[i];
}

void rl_run_link_centres(const rl_run *r, size_t k, double *cx, double *cy)
{
    const double *th = r->theta + k * (size_t)r->nlinks;
    double px = r->x[k], py = r->y[k], L = r->link_length;
    for (int i = 0; i < r->nlinks; i++) {
        double c = cos(th[i]), s = sin(th[i]);
        cx[i] = px + 0.5 * L * c;
        cy[i] = py + 0.5 * L * s;
        px += L * c;
        py += L * s;
    }
}
