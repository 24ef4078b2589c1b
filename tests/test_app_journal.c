/* test_app_journal.c: the sweep's results file (tools/app/sweep_journal.h): a record read
 * back has the same bits (20 000 random doubles of every magnitude and sign, and NaN,
 * +-Inf, -0, subnormals); the line's CRC-32 is the IEEE one (zlib's crc32 of the same
 * bytes, an independent implementation); a cut last line is dropped and the rest kept; a
 * damaged line before the last, a field twice, a field of another shard, a seed that does
 * not match the header are errors naming the line. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <unistd.h>

#include <cmocka.h>
#include <zlib.h>

#include "sweep_journal.h"

#define N_RANDOM 20000

static uint64_t rng_state = 0x9e3779b97f4a7c15ULL;
static uint64_t next64(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}
static double random_double(void)
{
    uint64_t b = next64();
    double x;
    memcpy(&x, &b, sizeof x);
    return x;
}
static int same_bits(double a, double b)
{
    if (isnan(a) && isnan(b))
        return 1;
    return memcmp(&a, &b, sizeof a) == 0;
}

static sj_header header(long K, long si, long sn)
{
    sj_header h;
    memset(&h, 0, sizeof h);
    snprintf(h.program, sizeof h.program, "snake-run 0.1.0");
    snprintf(h.program_hash, sizeof h.program_hash, "0123456789abcdef");
    snprintf(h.scenario, sizeof h.scenario, "scenarios/x \"quoted\".json");
    snprintf(h.scenario_hash, sizeof h.scenario_hash, "fedcba9876543210");
    h.fields = K;
    h.field_seed = 7;
    h.noise_seed = 11;
    h.shard_i = si;
    h.shard_n = sn;
    return h;
}

static sj_result result(int k, double x)
{
    sj_result m;
    memset(&m, 0, sizeof m);
    m.field = k;
    m.r.complete = k % 2;
    m.r.failed = !(k % 2);
    m.r.failure = k % 4;
    m.r.time_to_goal = x;
    m.r.min_clearance = -x / 3.0;
    m.r.collision_periods = k * 1000L;
    m.r.path_length = x * 1e-7;
    m.r.n_obstacles = 10;
    m.t_end = x * 3.0;
    return m;
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static char tmpl[] = "/tmp/test_app_journal.XXXXXX";

/* one file with header and records: written by sj_write_sorted, read back by sj_read */
static void test_round_trip_bits(void **state)
{
    (void)state;
    static const double edges[] = {0.0, -0.0, NAN, INFINITY, -INFINITY, 5e-324, -2.2250738585072014e-308,
                                   1.7976931348623157e308, 0.1, 1.0 / 3.0, 13.800000000000001};
    const long K = N_RANDOM + (long)(sizeof edges / sizeof edges[0]);
    sj_header h = header(K, 0, 1);
    sj_result *res = calloc((size_t)K, sizeof *res);
    char *got = calloc((size_t)K, 1);
    assert_non_null(res);
    assert_non_null(got);
    for (long k = 0; k < K; k++) {
        double x = k < N_RANDOM ? random_double() : edges[k - N_RANDOM];
        res[k] = result((int)k, x);
        got[k] = 1;
    }
    res[3].status = -1;
    snprintf(res[3].err, sizeof res[3].err, "plant diverged at t = 1.5 s: \"NaN\"\nline 2");
    char path[64], err[512];
    snprintf(path, sizeof path, "%s/a.jsonl", tmpl);
    assert_int_equal(sj_write_sorted(path, &h, res, got, err, sizeof err), 0);
    sj_journal j;
    int rc = sj_read(path, &j, err, sizeof err);
    if (rc)
        print_error("%s\n", err);
    assert_int_equal(rc, 0);
    assert_true(sj_same_sweep(&j.h, &h));
    assert_string_equal(j.h.scenario, h.scenario);
    assert_int_equal(j.n_records, K);
    assert_int_equal(j.dropped_tail, 0);
    long bad = 0;
    for (long k = 0; k < K; k++) {
        const sj_result *a = &res[k], *b = &j.res[k];
        bad += !j.got[k] || b->field != a->field || b->status != a->status ||
               b->r.complete != a->r.complete || b->r.failed != a->r.failed ||
               b->r.failure != a->r.failure || b->r.collision_periods != a->r.collision_periods ||
               b->r.n_obstacles != a->r.n_obstacles || !same_bits(b->r.time_to_goal, a->r.time_to_goal) ||
               !same_bits(b->r.min_clearance, a->r.min_clearance) ||
               !same_bits(b->r.path_length, a->r.path_length) || !same_bits(b->t_end, a->t_end);
    }
    if (bad)
        print_error("%ld of %ld records read back with other values\n", bad, K);
    assert_int_equal(bad, 0);
    assert_string_equal(j.res[3].err, res[3].err);
    sj_free(&j);
    unlink(path);
    free(res);
    free(got);
}

/* the checksum is zlib's crc32 of the bytes before ,"crc" */
static void test_crc_is_ieee(void **state)
{
    (void)state;
    char line[SJ_LINE_MAX];
    sj_result m = result(5, 17.25);
    int n = sj_format_record(&m, 12, line, sizeof line);
    assert_true(n > 20);
    assert_int_equal(line[n - 1], '\n');
    const char *key = strstr(line, ",\"crc\":\"");
    assert_non_null(key);
    assert_int_equal(line + n - 1 - key, 18);
    unsigned long want = crc32(0L, (const Bytef *)line, (uInt)(key - line));
    assert_int_equal(strtoul(key + 8, NULL, 16), want);
    n = sj_format_header(&(sj_header){.fields = 3, .shard_n = 1}, line, sizeof line);
    key = strstr(line, ",\"crc\":\"");
    assert_non_null(key);
    assert_int_equal(strtoul(key + 8, NULL, 16), crc32(0L, (const Bytef *)line, (uInt)(key - line)));
}

/* header + records k (of K = 6, shard 0/2) as lines */
static void lines(char *buf, size_t n, const int *ks, int nk, long si, long sn)
{
    sj_header h = header(6, si, sn);
    size_t len = (size_t)sj_format_header(&h, buf, n);
    for (int i = 0; i < nk; i++) {
        sj_result m = result(ks[i], 1.5 * ks[i]);
        len += (size_t)sj_format_record(&m, h.field_seed + ks[i], buf + len, n - len);
    }
}

static void test_cut_and_damage(void **state)
{
    (void)state;
    char text[4 * SJ_LINE_MAX], path[64], err[512];
    snprintf(path, sizeof path, "%s/b.jsonl", tmpl);
    sj_journal j;
    const int ks[] = {4, 0, 2};
    lines(text, sizeof text, ks, 3, 0, 2);
    size_t len = strlen(text);
    /* every cut inside the last record: that record dropped, the two before kept */
    const char *last = text + len - 1;
    while (last > text && last[-1] != '\n')
        last--;
    size_t start = (size_t)(last - text);
    for (size_t cut = start + 1; cut < len; cut++) {
        char save = text[cut];
        text[cut] = '\0';
        write_file(path, text);
        text[cut] = save;
        assert_int_equal(sj_read(path, &j, err, sizeof err), 0);
        assert_int_equal(j.n_records, 2);
        assert_int_equal(j.dropped_tail, 1);
        assert_int_equal(j.good_bytes, (long)start);
        assert_true(j.got[4] && j.got[0] && !j.got[2]);
        sj_free(&j);
    }
    /* a damaged byte in the second record, the third after it: an error naming line 3 */
    char *second = strchr(strchr(text, '\n') + 1, '\n') + 1;
    char *p = strstr(second, "\"obstacles\":10");
    assert_non_null(p);
    p[13] = '1';
    p[12] = '9';
    write_file(path, text);
    assert_int_equal(sj_read(path, &j, err, sizeof err), -1);
    assert_non_null(strstr(err, "b.jsonl:3: checksum mismatch"));
    /* a field twice; a field of shard 1/2 in shard 0/2 */
    const int twice[] = {0, 2, 0};
    lines(text, sizeof text, twice, 3, 0, 2);
    write_file(path, text);
    assert_int_equal(sj_read(path, &j, err, sizeof err), -1);
    assert_non_null(strstr(err, ":4: the field is there twice"));
    const int other[] = {0, 3};
    lines(text, sizeof text, other, 2, 0, 2);
    write_file(path, text);
    assert_int_equal(sj_read(path, &j, err, sizeof err), -1);
    assert_non_null(strstr(err, ":3: a field of another shard"));
    /* a record whose seed is not the header's field_seed + field */
    sj_header h = header(6, 0, 1);
    len = (size_t)sj_format_header(&h, text, sizeof text);
    sj_result m = result(1, 2.0);
    sj_format_record(&m, h.field_seed + 2, text + len, sizeof text - len);
    write_file(path, text);
    assert_int_equal(sj_read(path, &j, err, sizeof err), -1);
    assert_non_null(strstr(err, ":2: seed is not"));
    /* no file; not a header */
    unlink(path);
    assert_int_equal(sj_read(path, &j, err, sizeof err), 1);
    write_file(path, "{\"a\":1}\n");
    assert_int_equal(sj_read(path, &j, err, sizeof err), -1);
    assert_non_null(strstr(err, "b.jsonl:1: "));
    unlink(path);
}

int main(void)
{
    if (!mkdtemp(tmpl))
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip_bits),
        cmocka_unit_test(test_crc_is_ieee),
        cmocka_unit_test(test_cut_and_damage),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    rmdir(tmpl);
    return rc;
}
