/* test_run_fmt.c: run_fmt_g9 (tools/run/run_fmt.h, log.csv's number formatter) writes exactly
 * what snprintf "%.9g" writes: millions of random doubles (every bit pattern, and
 * log-uniform magnitudes over the fast path's range and beyond), the edges (zeros,
 * subnormals, 1e-300, 1e300, NaN, Inf, the largest and smallest doubles) and the values
 * next to every rounding boundary (ties at 9 digits, and those that round up to the next
 * power of ten), each with its neighbours one ulp away. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include <cmocka.h>

#include "run_fmt.h"

#define RANDOM_BITS 2000000   /* random 64-bit patterns */
#define RANDOM_LOG 2000000    /* log-uniform in [1e-16, 1e11], either sign */
/* Share of the log-uniform values in the fast path's range [1e-14, 1e9) that it takes:
 * all of them but those within rounding of 1e-14 (10^s would need s = 23). */
#define FAST_SHARE_MIN 0.9999

static uint64_t rng_state = 0x243f6a8885a308d3ULL;
static uint64_t next64(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static long n_checked, n_fast, n_bad;

static void check(double x)
{
    char a[RUN_FMT_G9_MAX], b[64];
    const int la = run_fmt_g9(a, x);
    const int lb = snprintf(b, sizeof b, "%.9g", x);
    char f[RUN_FMT_G9_MAX];
    if (run_fmt_g9_fast(f, x) >= 0)
        n_fast++;
    n_checked++;
    if (la != lb || strcmp(a, b) != 0) {
        if (n_bad++ < 10)
            printf("# MISMATCH %a: run_fmt_g9 '%s', snprintf '%s'\n", x, a, b);
    }
}

static void check_around(double x)
{
    check(x);
    check(nextafter(x, INFINITY));
    check(nextafter(x, -INFINITY));
    check(-x);
}

static void test_edges(void **st)
{
    (void)st;
    n_checked = n_fast = n_bad = 0;
    const double edge[] = {0.0, -0.0, NAN, -NAN, INFINITY, -INFINITY, 1e-300, 1e300, -1e-300,
                           -1e300, 4.9406564584124654e-324, 2.2250738585072014e-308,
                           2.2250738585072009e-308, 1.7976931348623157e308, 1e-14, 1e-15,
                           1e9, 999999999.0, 999999999.5, 999999999.49999994, 0.0001, 0.00001,
                           0.0009999999995, 99999.99995, 1.0, 0.1, 0.5, 2.0 / 3.0, 4.62592927e-17,
                           123456789.0, 12345678.95, 1e8, 1e-4 * 0.99999999995};
    for (size_t i = 0; i < sizeof edge / sizeof edge[0]; i++)
        check_around(edge[i]);
    /* every subnormal binade, and powers of two and ten over the whole range */
    for (int k = -1074; k <= 1023; k++)
        check_around(ldexp(1.0, k));
    for (int k = -323; k <= 308; k++)
        check_around(strtod(((char[16]){0}), NULL) + pow(10.0, k));
    /* ties and near-ties at 9 significant digits: (N + 1/2) 10^e for many N and every e of
     * the fast path and beyond, and the round-up-to-a-power-of-ten values 9.999999995 10^e */
    for (int e = -20; e <= 12; e++) {
        for (int r = 0; r < 2000; r++) {
            const double nn = 100000000.0 + (double)(next64() % 900000000u);
            check_around((nn + 0.5) * pow(10.0, e - 8));
        }
        check_around(9.999999995 * pow(10.0, e));
        check_around(9.9999999949999 * pow(10.0, e));
        /* exactly representable ties: small integers and binary fractions */
        check_around(1234567885.0 * pow(10.0, e < 0 ? 0 : e));
    }
    for (long nn = 100000000; nn < 100000000 + 20000; nn++) /* x.5 ties of 9-digit integers */
        check_around(nn + 0.5);
    printf("# edges: %ld values, %ld on the fast path, %ld mismatches\n", n_checked, n_fast, n_bad);
    assert_int_equal(n_bad, 0);
}

static void test_random_bits(void **st)
{
    (void)st;
    n_checked = n_fast = n_bad = 0;
    for (long i = 0; i < RANDOM_BITS; i++) {
        uint64_t u = next64();
        double x;
        memcpy(&x, &u, sizeof x);
        check(x);
    }
    printf("# random bit patterns: %ld values, %ld on the fast path, %ld mismatches\n", n_checked,
           n_fast, n_bad);
    assert_int_equal(n_bad, 0);
}

static void test_random_log(void **st)
{
    (void)st;
    n_checked = n_fast = n_bad = 0;
    long in_range = 0, fast_in_range = 0;
    for (long i = 0; i < RANDOM_LOG; i++) {
        const double ex = -16.0 + 27.0 * (double)(next64() >> 11) * 0x1.0p-53;
        double x = pow(10.0, ex);
        if (next64() & 1)
            x = -x;
        const long f0 = n_fast;
        check(x);
        if (fabs(x) >= 1e-14 && fabs(x) < 1e9) {
            in_range++;
            fast_in_range += n_fast - f0;
        }
    }
    printf("# log-uniform: %ld values, %ld on the fast path (%ld of %ld in its range), %ld "
           "mismatches\n",
           n_checked, n_fast, fast_in_range, in_range, n_bad);
    assert_int_equal(n_bad, 0);
    assert_true((double)fast_in_range >= FAST_SHARE_MIN * (double)in_range);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_edges),
        cmocka_unit_test(test_random_bits),
        cmocka_unit_test(test_random_log),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
