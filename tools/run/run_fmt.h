/* run_fmt.h: printf's "%.9g" without printf, for log.csv.
 *
 * run_fmt_g9(buf, x) writes what snprintf(buf, n, "%.9g", x) writes (C locale) and returns its
 * length (at most RUN_FMT_G9_MAX - 1 characters, NUL-terminated).  Byte-identical for every
 * double: zeros and |x| in [1e-14, 1e9) take an exact fast path (x 10^s, s <= 22, as an
 * exact double-double product, rounded half to even like glibc); NaN, Inf and other
 * magnitudes call snprintf.  tests/test_run_fmt.c checks it against snprintf.
 * run_fmt_g9_fast is the fast path alone: -1 where it does not apply. */
#ifndef SNAKE_RUN_FMT_H
#define SNAKE_RUN_FMT_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#define RUN_FMT_G9_MAX 32

/* Exact product a b = hi + lo (Dekker's TwoProduct with Veltkamp's split, round to nearest,
 * no overflow or underflow in the range used here). */
static inline void run_fmt_two_prod(double a, double b, double *hi, double *lo)
{
    const double split = 134217729.0; /* 2^27 + 1 */
    const double p = a * b;
    double t = split * a;
    const double ah = t - (t - a), al = a - ah;
    t = split * b;
    const double bh = t - (t - b), bl = b - bh;
    *hi = p;
    *lo = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
}

static inline int run_fmt_g9_fast(char *buf, double x)
{
    static const double p10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                   1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                   1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    char *o = buf;
    double a = x;
    if (a < 0.0) {
        a = -a;
        *o++ = '-';
    }
    if (a == 0.0) { /* "0", "-0" (the sign was written above, or is in signbit) */
        if (signbit(x) && o == buf)
            *o++ = '-';
        *o++ = '0';
        *o = '\0';
        return (int)(o - buf);
    }
    if (!(a >= 1e-14 && a < 1e9)) /* also NaN */
        return -1;
    /* s with a 10^s in [1e8, 1e9): estimate from the binary exponent, then correct with
     * exact comparisons of the double-double product. */
    uint64_t bits;
    memcpy(&bits, &a, sizeof bits);
    const int k = (int)((bits >> 52) & 0x7ff) - 1023; /* a in [2^k, 2^(k+1)), a normal */
    /* floor(k log10 2) within one (1233 / 4096 ~ log10 2) */
    const int est = k >= 0 ? (k * 1233) >> 12 : -((-k * 1233 + 4095) >> 12);
    int s = 8 - est;
    s = s < 0 ? 0 : s > 22 ? 22 : s;
    /* est is floor(log10 a) or one below it: one rounded product tells which (only a product
     * that rounds onto 1e9 itself is left to the exact test below) */
    if (a * p10[s] > 1e9 && s > 0)
        s--;
    double hi, lo;
    for (;;) { /* exact: normally one pass */
        run_fmt_two_prod(a, p10[s], &hi, &lo);
        if (hi < 1e8 || (hi == 1e8 && lo < 0.0)) {
            if (s == 22)
                return -1;
            s++;
        } else if (hi > 1e9 || (hi == 1e9 && lo >= 0.0)) {
            if (s == 0)
                return -1;
            s--;
        } else {
            break;
        }
    }
    int e = 8 - s; /* decimal exponent of a */
    /* round hi + lo to an integer, ties to even: hi < 2^30, so its fraction is exact */
    const double n0 = (double)(uint32_t)hi; /* floor: hi is positive */
    const double d = ((hi - n0) - 0.5) + lo; /* its sign is that of the exact difference */
    uint32_t n = (uint32_t)n0;
    if (d > 0.0 || (d == 0.0 && (n & 1u)))
        n++;
    if (n == 1000000000u) { /* rounded up to the next power of ten */
        n = 100000000u;
        e++;
    }
    /* nine digits, two at a time from a table of "00" .. "99" */
    static const char pairs[201] = "00010203040506070809101112131415161718192021222324"
                                   "25262728293031323334353637383940414243444546474849"
                                   "50515253545556575859606162636465666768697071727374"
                                   "75767778798081828384858687888990919293949596979899";
    char dg[9];
    for (int i = 7; i >= 1; i -= 2) {
        const uint32_t r = n % 100u;
        n /= 100u;
        dg[i] = pairs[2 * r];
        dg[i + 1] = pairs[2 * r + 1];
    }
    dg[0] = (char)('0' + n);
    int nd = 9; /* significant digits left after dropping trailing zeros */
    while (nd > 1 && dg[nd - 1] == '0')
        nd--;
    if (e >= -4 && e < 9) { /* %f style with 8 - e decimals */
        if (e < 0) {
            *o++ = '0';
            *o++ = '.';
            for (int i = 0; i < -e - 1; i++)
                *o++ = '0';
            memcpy(o, dg, (size_t)nd);
            o += nd;
        } else {
            memcpy(o, dg, (size_t)e + 1);
            o += e + 1;
            if (nd > e + 1) {
                *o++ = '.';
                memcpy(o, dg + e + 1, (size_t)(nd - e - 1));
                o += nd - e - 1;
            }
        }
    } else { /* %e style: d.dddddddde+XX */
        *o++ = dg[0];
        if (nd > 1) {
            *o++ = '.';
            memcpy(o, dg + 1, (size_t)(nd - 1));
            o += nd - 1;
        }
        *o++ = 'e';
        int ae = e;
        if (ae < 0) {
            *o++ = '-';
            ae = -ae;
        } else {
            *o++ = '+';
        }
        *o++ = (char)('0' + ae / 10); /* |e| <= 14 here */
        *o++ = (char)('0' + ae % 10);
    }
    *o = '\0';
    return (int)(o - buf);
}

static inline int run_fmt_g9(char *buf, double x)
{
    const int n = run_fmt_g9_fast(buf, x);
    if (n >= 0)
        return n;
    return snprintf(buf, RUN_FMT_G9_MAX, "%.9g", x);
}

#endif
