/* run_fmt.h: printf's "%.9g" without printf, for log.csv.
 *
 * run_fmt_g9(buf, x) writes what snprintf(buf, n, "%.9g", x) writes (C locale) and returns its
 * length (at most RUN_FMT_G9_MAX - 1 characters, NUL-terminated).  Byte-identical for every
 * double: zeros and |x| in [1e-14, 1e9) take an exact fast path (x 10^s, s <= 22, as an
 * exact double-double product, rounded half to even like glibc); NaN, Inf and other
 * magnitudes call snprintf.  tests/test_run_fmt.c checks it against snprintf.  It may write
 * any of buf's RUN_FMT_G9_MAX bytes past the NUL.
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
    double p = a * p10[s];
    if (p > 1e9 && s > 0)
        p = a * p10[--s];
    uint32_t n;
    /* p is within half an ulp (at most 2^-24 below 2^30) of a 10^s: away from the range's ends
     * and from a tie, its rounding to an integer is that of the exact product. */
    const double fl = (double)(uint32_t)p; /* floor: 0 <= p <= 1e9 */
    const double fr = p - fl;              /* exact */
    if (p >= 100000001.0 && p < 999999999.0 && (fr < 0.499999 || fr > 0.500001)) {
        n = (uint32_t)fl + (fr > 0.5);
    } else {
        double hi, lo;
        for (;;) { /* exact */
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
        /* round hi + lo to an integer, ties to even: hi < 2^30, so its fraction is exact */
        const double n0 = (double)(uint32_t)hi; /* floor: hi is positive */
        const double d = ((hi - n0) - 0.5) + lo; /* its sign is that of the exact difference */
        n = (uint32_t)n0;
        if (d > 0.0 || (d == 0.0 && (n & 1u)))
            n++;
    }
    int e = 8 - s; /* decimal exponent of a */
    if (n == 1000000000u) { /* rounded up to the next power of ten */
        n = 100000000u;
        e++;
    }
    /* nine digits: the first, then four pairs from a table of "00" .. "99" */
    static const char pairs[201] = "00010203040506070809101112131415161718192021222324"
                                   "25262728293031323334353637383940414243444546474849"
                                   "50515253545556575859606162636465666768697071727374"
                                   "75767778798081828384858687888990919293949596979899";
    if (e >= -4 && e < 0) { /* %f style "0.000ddd": the zeros in one store */
        memcpy(o, "0.000000", 8);
        o += 1 - e;
    }
    /* the digits at o (at most 16 bytes past buf: within RUN_FMT_G9_MAX) */
    const uint32_t d0 = n / 100000000u, r8 = n - d0 * 100000000u;
    const uint32_t h4 = r8 / 10000u, l4 = r8 - h4 * 10000u;
    const uint32_t p1 = h4 / 100u, p3 = l4 / 100u;
    o[0] = (char)('0' + d0);
    memcpy(o + 1, pairs + 2 * p1, 2);
    memcpy(o + 3, pairs + 2 * (h4 - 100u * p1), 2);
    memcpy(o + 5, pairs + 2 * p3, 2);
    memcpy(o + 7, pairs + 2 * (l4 - 100u * p3), 2);
    int nd = 9; /* significant digits left after dropping trailing zeros */
    while (nd > 1 && o[nd - 1] == '0')
        nd--;
    if (e < 0 && e >= -4) {
        o += nd;
    } else if (e >= 0 && e < 9) { /* %f style: e + 1 digits, then the point and the rest */
        if (nd > e + 1) {
            char tail[8];
            memcpy(tail, o + e + 1, 8);
            o[e + 1] = '.';
            memcpy(o + e + 2, tail, 8);
            o += nd + 1;
        } else {
            o += e + 1;
        }
    } else { /* %e style: d.dddddddde+XX */
        if (nd > 1) {
            char tail[8];
            memcpy(tail, o + 1, 8);
            o[1] = '.';
            memcpy(o + 2, tail, 8);
            o += nd + 1;
        } else {
            o += 1;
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
