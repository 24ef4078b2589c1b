/* sweep_journal.c: a sweep's results file (sweep_journal.h). */
#include "sweep_journal.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <jansson.h>

#include "atomic_file.h"

#define CRC_SUFFIX_LEN 18 /* ,"crc":"xxxxxxxx"} */

static uint32_t crc32_ieee(const char *p, size_t n)
{
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; i++) {
        c ^= (unsigned char)p[i];
        for (int b = 0; b < 8; b++)
            c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return c ^ 0xFFFFFFFFu;
}

int sj_hash_file(const char *path, char hex[32])
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    uint64_t h = 0xcbf29ce484222325ull;
    unsigned char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0)
        for (size_t i = 0; i < n; i++)
            h = (h ^ buf[i]) * 0x100000001b3ull;
    int bad = ferror(f);
    fclose(f);
    if (bad)
        return -1;
    snprintf(hex, 32, "%016llx", (unsigned long long)h);
    return 0;
}

int sj_same_sweep(const sj_header *a, const sj_header *b)
{
    return !strcmp(a->program, b->program) && !strcmp(a->program_hash, b->program_hash) &&
           !strcmp(a->scenario, b->scenario) && !strcmp(a->scenario_hash, b->scenario_hash) &&
           a->fields == b->fields && a->field_seed == b->field_seed &&
           a->noise_seed == b->noise_seed;
}

void sj_header_diff(const sj_header *a, const sj_header *b, char *buf, size_t n)
{
    if (strcmp(a->program, b->program))
        snprintf(buf, n, "program %s, not %s", a->program, b->program);
    else if (strcmp(a->program_hash, b->program_hash))
        snprintf(buf, n, "another build of %s (executable hash %s, not %s)", a->program,
                 a->program_hash, b->program_hash);
    else if (strcmp(a->scenario, b->scenario))
        snprintf(buf, n, "scenario %s, not %s", a->scenario, b->scenario);
    else if (strcmp(a->scenario_hash, b->scenario_hash))
        snprintf(buf, n, "scenario %s changed since (hash %s, not %s)", a->scenario,
                 a->scenario_hash, b->scenario_hash);
    else if (a->fields != b->fields)
        snprintf(buf, n, "%ld fields, not %ld", a->fields, b->fields);
    else if (a->field_seed != b->field_seed || a->noise_seed != b->noise_seed)
        snprintf(buf, n, "seeds %lld/%lld, not %lld/%lld", a->field_seed, a->noise_seed,
                 b->field_seed, b->noise_seed);
    else if (a->shard_i != b->shard_i || a->shard_n != b->shard_n)
        snprintf(buf, n, "shard %ld/%ld, not %ld/%ld", a->shard_i, a->shard_n, b->shard_i,
                 b->shard_n);
    else
        snprintf(buf, n, "the same sweep");
}

/* Dumps o (consumed) and appends the crc key and a newline. */
static int finish_line(json_t *o, char *buf, size_t n)
{
    char *s = o ? json_dumps(o, JSON_COMPACT | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(17))
                : NULL;
    json_decref(o);
    if (!s)
        return -1;
    size_t len = strlen(s);
    if (len < 2 || len + CRC_SUFFIX_LEN + 2 > n) {
        free(s);
        return -1;
    }
    len--; /* drop the closing brace: the crc covers what precedes its key */
    memcpy(buf, s, len);
    free(s);
    uint32_t c = crc32_ieee(buf, len);
    int w = snprintf(buf + len, n - len, ",\"crc\":\"%08x\"}\n", (unsigned)c);
    return (int)len + w;
}

static json_t *real_or_name(double x)
{
    if (isfinite(x))
        return json_real(x);
    return json_string(isnan(x) ? "nan" : x > 0 ? "inf" : "-inf");
}

int sj_format_header(const sj_header *h, char *buf, size_t n)
{
    char shard[64];
    snprintf(shard, sizeof shard, "%ld/%ld", h->shard_i, h->shard_n);
    json_t *o = json_pack("{sisssssssssIsIsIss}", "snake_sweep", 1, "program", h->program,
                          "program_hash", h->program_hash, "scenario", h->scenario,
                          "scenario_hash", h->scenario_hash, "fields", (json_int_t)h->fields,
                          "field_seed", (json_int_t)h->field_seed, "noise_seed",
                          (json_int_t)h->noise_seed, "shard", shard);
    return finish_line(o, buf, n);
}

int sj_format_record(const sj_result *m, long long seed, char *buf, size_t n)
{
    json_t *o = json_pack("{sisIsssbsbsisososIsosisoso}", "field", m->field, "seed",
                          (json_int_t)seed, "status", m->status ? "error" : "ran", "complete",
                          m->r.complete, "failed", m->r.failed, "failure", m->r.failure,
                          "time_to_goal", real_or_name(m->r.time_to_goal), "min_clearance",
                          real_or_name(m->r.min_clearance), "collision_periods",
                          (json_int_t)m->r.collision_periods, "path_length",
                          real_or_name(m->r.path_length), "obstacles", m->r.n_obstacles,
                          "t_end", real_or_name(m->t_end), "error",
                          m->status ? json_string(m->err) : json_null());
    return finish_line(o, buf, n);
}

/* Checks the crc of one line (no '\n') and parses it; NULL with a reason in why. */
static json_t *parse_line(const char *p, size_t len, const char **why)
{
    static const char key[] = ",\"crc\":\"";
    if (len < CRC_SUFFIX_LEN + 2 || memcmp(p + len - CRC_SUFFIX_LEN, key, sizeof key - 1) ||
        p[len - 1] != '}' || p[len - 2] != '"') {
        *why = "no checksum at the end of the line";
        return NULL;
    }
    size_t body = len - CRC_SUFFIX_LEN;
    char hex[9];
    memcpy(hex, p + body + sizeof key - 1, 8);
    hex[8] = '\0';
    char *end;
    unsigned long c = strtoul(hex, &end, 16);
    if (*end || c != crc32_ieee(p, body)) {
        *why = "checksum mismatch (a damaged line)";
        return NULL;
    }
    char *tmp = malloc(body + 2);
    if (!tmp) {
        *why = "out of memory";
        return NULL;
    }
    memcpy(tmp, p, body);
    tmp[body] = '}';
    tmp[body + 1] = '\0';
    json_t *o = json_loadb(tmp, body + 1, 0, NULL);
    free(tmp);
    if (!json_is_object(o)) {
        json_decref(o);
        *why = "not a JSON object";
        return NULL;
    }
    return o;
}

static int get_double(const json_t *o, const char *k, double *x)
{
    const json_t *v = json_object_get(o, k);
    if (json_is_number(v)) {
        *x = json_number_value(v);
        return 0;
    }
    const char *s = json_string_value(v);
    if (!s)
        return -1;
    if (!strcmp(s, "nan"))
        *x = NAN;
    else if (!strcmp(s, "inf"))
        *x = INFINITY;
    else if (!strcmp(s, "-inf"))
        *x = -INFINITY;
    else
        return -1;
    return 0;
}

static int get_int(const json_t *o, const char *k, long long *x)
{
    const json_t *v = json_object_get(o, k);
    if (!json_is_integer(v))
        return -1;
    *x = json_integer_value(v);
    return 0;
}

static int get_str(const json_t *o, const char *k, char *buf, size_t n)
{
    const char *s = json_string_value(json_object_get(o, k));
    if (!s || strlen(s) >= n)
        return -1;
    memcpy(buf, s, strlen(s) + 1);
    return 0;
}

static int parse_header(const json_t *o, sj_header *h, const char **why)
{
    long long v, K, fs, ns;
    char shard[64];
    memset(h, 0, sizeof *h);
    if (get_int(o, "snake_sweep", &v) || v != 1) {
        *why = "not a snake-run sweep header (snake_sweep: 1)";
        return -1;
    }
    if (get_str(o, "program", h->program, sizeof h->program) ||
        get_str(o, "program_hash", h->program_hash, sizeof h->program_hash) ||
        get_str(o, "scenario", h->scenario, sizeof h->scenario) ||
        get_str(o, "scenario_hash", h->scenario_hash, sizeof h->scenario_hash) ||
        get_int(o, "fields", &K) || get_int(o, "field_seed", &fs) ||
        get_int(o, "noise_seed", &ns) || get_str(o, "shard", shard, sizeof shard)) {
        *why = "a header item is missing or has the wrong type";
        return -1;
    }
    char *end;
    errno = 0;
    h->shard_i = strtol(shard, &end, 10);
    if (*end != '/' || errno) {
        *why = "shard is not i/n";
        return -1;
    }
    h->shard_n = strtol(end + 1, &end, 10);
    if (*end || h->shard_n < 1 || h->shard_i < 0 || h->shard_i >= h->shard_n || K < 1 ||
        K > 100000000L) {
        *why = "shard or fields out of range";
        return -1;
    }
    h->fields = (long)K;
    h->field_seed = fs;
    h->noise_seed = ns;
    return 0;
}

static int parse_record(const json_t *o, const sj_header *h, sj_result *m, const char **why)
{
    long long k, seed, fail, coll, nobs;
    char status[16];
    memset(m, 0, sizeof *m);
    const json_t *c = json_object_get(o, "complete"), *f = json_object_get(o, "failed");
    if (get_int(o, "field", &k) || get_int(o, "seed", &seed) ||
        get_str(o, "status", status, sizeof status) || !json_is_boolean(c) ||
        !json_is_boolean(f) || get_int(o, "failure", &fail) ||
        get_double(o, "time_to_goal", &m->r.time_to_goal) ||
        get_double(o, "min_clearance", &m->r.min_clearance) ||
        get_int(o, "collision_periods", &coll) ||
        get_double(o, "path_length", &m->r.path_length) || get_int(o, "obstacles", &nobs) ||
        get_double(o, "t_end", &m->t_end)) {
        *why = "a record item is missing or has the wrong type";
        return -1;
    }
    if (k < 0 || k >= h->fields) {
        *why = "field index out of range";
        return -1;
    }
    if (k % h->shard_n != h->shard_i) {
        *why = "a field of another shard";
        return -1;
    }
    if (seed != h->field_seed + k) {
        *why = "seed is not the header's field_seed + field";
        return -1;
    }
    m->field = (int)k;
    m->r.complete = json_is_true(c);
    m->r.failed = json_is_true(f);
    m->r.failure = (int)fail;
    m->r.collision_periods = (long)coll;
    m->r.n_obstacles = (int)nobs;
    if (!strcmp(status, "ran")) {
        m->status = 0;
    } else if (!strcmp(status, "error")) {
        m->status = -1;
        if (get_str(o, "error", m->err, sizeof m->err)) {
            *why = "an error record without its message";
            return -1;
        }
    } else {
        *why = "status is neither ran nor error";
        return -1;
    }
    return 0;
}

void sj_free(sj_journal *j)
{
    free(j->res);
    free(j->got);
    j->res = NULL;
    j->got = NULL;
}

int sj_read(const char *path, sj_journal *j, char *err, size_t errlen)
{
    memset(j, 0, sizeof *j);
    FILE *f = fopen(path, "rb");
    if (!f) {
        if (errno == ENOENT)
            return 1;
        snprintf(err, errlen, "%s: cannot read: %s", path, strerror(errno));
        return -1;
    }
    char *line = malloc(SJ_LINE_MAX + 2);
    if (!line) {
        fclose(f);
        snprintf(err, errlen, "%s: out of memory", path);
        return -1;
    }
    long lineno = 0, pos = 0;
    int rc = 0;
    const char *why = NULL;
    /* a bad line is an error unless it is the last one (a write cut short) */
    long bad_line = 0;
    const char *bad_why = NULL;
    for (;;) {
        size_t len = 0;
        int ch = 0;
        while (len <= SJ_LINE_MAX && (ch = getc(f)) != EOF && ch != '\n')
            line[len++] = (char)ch;
        if (len == 0 && ch == EOF)
            break;
        lineno++;
        if (bad_line) { /* a bad line followed by another: damage, not a cut write */
            snprintf(err, errlen, "%s:%ld: %s", path, bad_line, bad_why);
            rc = -1;
            break;
        }
        if (len > SJ_LINE_MAX) {
            while ((ch = getc(f)) != EOF && ch != '\n') {
            }
            bad_line = lineno, bad_why = "line too long";
            continue;
        }
        if (ch != '\n') { /* the end of the file without a newline: partial */
            bad_line = lineno, bad_why = "a partial last line";
            continue;
        }
        json_t *o = parse_line(line, len, &why);
        if (!o) {
            bad_line = lineno, bad_why = why;
            continue;
        }
        if (lineno == 1) {
            int e = parse_header(o, &j->h, &why);
            json_decref(o);
            if (e) {
                snprintf(err, errlen, "%s:1: %s", path, why);
                rc = -1;
                break;
            }
            j->res = calloc((size_t)j->h.fields, sizeof *j->res);
            j->got = calloc((size_t)j->h.fields, 1);
            if (!j->res || !j->got) {
                snprintf(err, errlen, "%s: out of memory", path);
                rc = -1;
                break;
            }
        } else {
            sj_result m;
            int e = parse_record(o, &j->h, &m, &why);
            json_decref(o);
            if (!e && j->got[m.field])
                e = -1, why = "the field is there twice";
            if (e) {
                snprintf(err, errlen, "%s:%ld: %s", path, lineno, why);
                rc = -1;
                break;
            }
            j->res[m.field] = m;
            j->got[m.field] = 1;
            j->n_records++;
        }
        pos += (long)len + 1;
        j->good_bytes = pos;
    }
    if (rc == 0 && bad_line) {
        if (bad_line == 1) { /* not even a header: nothing to resume */
            snprintf(err, errlen, "%s:1: %s", path, bad_why);
            rc = -1;
        } else {
            j->dropped_tail = 1;
        }
    }
    if (rc == 0 && lineno == 0) {
        snprintf(err, errlen, "%s: empty", path);
        rc = -1;
    }
    if (rc == 0 && ferror(f)) {
        snprintf(err, errlen, "%s: cannot read: %s", path, strerror(errno));
        rc = -1;
    }
    free(line);
    fclose(f);
    if (rc)
        sj_free(j);
    return rc;
}

int sj_write_sorted(const char *path, const sj_header *h, const sj_result *res,
                    const char *got, char *err, size_t errlen)
{
    atomic_file a;
    if (atomic_file_open(&a, path, err, errlen))
        return -1;
    char line[SJ_LINE_MAX];
    int len = sj_format_header(h, line, sizeof line);
    int bad = len < 0 || fwrite(line, 1, (size_t)len, a.f) != (size_t)len;
    for (long k = 0; k < h->fields && !bad; k++) {
        if (!got[k])
            continue;
        len = sj_format_record(&res[k], h->field_seed + k, line, sizeof line);
        bad = len < 0 || fwrite(line, 1, (size_t)len, a.f) != (size_t)len;
    }
    if (bad) {
        snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
        atomic_file_abort(&a);
        return -1;
    }
    return atomic_file_commit(&a, err, errlen);
}

int sj_append(int fd, const char *line, size_t len)
{
    ssize_t w;
    do
        w = write(fd, line, len);
    while (w < 0 && errno == EINTR);
    if (w != (ssize_t)len) {
        if (w >= 0)
            errno = ENOSPC;
        return -1;
    }
    return fdatasync(fd);
}
