/* kernel_test_util.h: deterministic random numbers and model helpers for the kernel tests. */
#ifndef KERNEL_TEST_UTIL_H
#define KERNEL_TEST_UTIL_H

#include <math.h>
#include <stdint.h>

#include "snake/kernel.h"

/* splitmix64: a fixed seed gives the same states on every machine. */
static inline uint64_t kt_next(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/* Uniform in [lo, hi). */
static inline double kt_uniform(uint64_t *s, double lo, double hi)
{
    return lo + (hi - lo) * (double)(kt_next(s) >> 11) * 0x1.0p-53;
}

static inline double kt_norm2(const double *a, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++)
        s += a[i] * a[i];
    return sqrt(s);
}

static inline double kt_diff2(const double *a, const double *b, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++)
        s += (a[i] - b[i]) * (a[i] - b[i]);
    return sqrt(s);
}

/* A finished n-link model with random links (mass 0.05..0.3 kg, half-length 0.03..0.15 m,
 * half-width 0.005..0.05 m, mu_t 0.01..0.2, mu_n 0.2..1); viscous: also c_t 0.01..0.5,
 * c_n 0.1..2 N s/m (drawn after the others), and the friction model fr.  NULL on failure. */
static inline sk_model *kt_random_model(int n, uint64_t *rng, int viscous, sk_friction fr)
{
    sk_model *m = sk_model_new(n);
    if (!m) return NULL;
    for (int i = 0; i < n; i++) {
        m->mass[i] = kt_uniform(rng, 0.05, 0.3);
        m->half_len[i] = kt_uniform(rng, 0.03, 0.15);
        m->half_wid[i] = kt_uniform(rng, 0.005, 0.05);
        m->mu_t[i] = kt_uniform(rng, 0.01, 0.2);
        m->mu_n[i] = kt_uniform(rng, 0.2, 1.0);
        if (viscous) {
            m->c_t[i] = kt_uniform(rng, 0.01, 0.5);
            m->c_n[i] = kt_uniform(rng, 0.1, 2.0);
        }
    }
    if (viscous) m->friction = fr;
    char err[200];
    if (sk_model_finish(m, err, sizeof err)) {
        sk_model_free(m);
        return NULL;
    }
    return m;
}

/* A random state: base position in +-2 m and velocity in +-1 m/s, link angles in +-pi,
 * rates in +-3 rad/s, link wrenches in +-0.5, joint torques in +-1 N m. */
static inline void kt_random_state(const sk_model *m, sk_data *d, uint64_t *rng)
{
    const int n = m->n;
    d->q[0] = kt_uniform(rng, -2.0, 2.0);
    d->q[1] = kt_uniform(rng, -2.0, 2.0);
    d->qd[0] = kt_uniform(rng, -1.0, 1.0);
    d->qd[1] = kt_uniform(rng, -1.0, 1.0);
    for (int i = 0; i < n; i++) {
        d->q[2 + i] = kt_uniform(rng, -3.14159, 3.14159);
        d->qd[2 + i] = kt_uniform(rng, -3.0, 3.0);
        for (int k = 0; k < 3; k++)
            d->fext[3 * i + k] = kt_uniform(rng, -0.5, 0.5);
    }
    for (int i = 0; i < n - 1; i++)
        d->tau[i] = kt_uniform(rng, -1.0, 1.0);
}

#endif
