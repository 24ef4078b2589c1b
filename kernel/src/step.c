/* step.c: fixed-step integrators (semi-implicit Euler, classic RK4, Euler implicit in the
 * friction, the Rosenbrock step of aba.c) and state checks. */
#include <math.h>

#include "kernel_internal.h"

/* Default steps, from the convergence study on the paper's robot and gait
 * (docs/kernel-step.md, build/bin/snake-step-study).  Both divide the 2 ms control
 * period (so do the IMPLICIT and ROSENBROCK defaults). */
#define SK_DEFAULT_DT_RK4 0.25e-3
#define SK_DEFAULT_DT_EULER 0.0625e-3
#define SK_DEFAULT_DT_IMPLICIT 1e-3
#define SK_DEFAULT_DT_ROSENBROCK 1e-3

double sk_default_dt(sk_integrator integ)
{
    if (integ == SK_EULER)
        return SK_DEFAULT_DT_EULER;
    if (integ == SK_IMPLICIT)
        return SK_DEFAULT_DT_IMPLICIT;
    if (integ == SK_ROSENBROCK)
        return SK_DEFAULT_DT_ROSENBROCK;
    return SK_DEFAULT_DT_RK4;
}

/* Coordinate index k of q/qd/qdd to the 1-based link it belongs to (0: x, y). */
static int coord_link(int k)
{
    return k < 2 ? 0 : k - 1;
}

/* First non-finite value (q, qd, qdd), else first speed beyond the limit.  A quick pass
 * first: 0 x (a NaN or an infinity) is NaN, so the sum below is 0 unless one of them is
 * not finite; the loops that find which run only then. */
static void check_state(const sk_model *m, sk_data *d)
{
    if (d->warn.code != SK_OK)
        return;
    const int nq = m->n + 2;
    double nan_sum = 0.0, vmax = 0.0;
    for (int k = 0; k < nq; k++) {
        nan_sum += (d->q[k] * 0.0 + d->qd[k] * 0.0) + d->qdd[k] * 0.0;
        const double v = fabs(d->qd[k]);
        vmax = v > vmax ? v : vmax;
    }
    if (nan_sum == 0.0 && !(vmax > m->runaway_speed))
        return;
    for (int k = 0; k < nq; k++) {
        if (!isfinite(d->q[k]) || !isfinite(d->qd[k]) || !isfinite(d->qdd[k])) {
            d->warn.code = SK_WARN_NONFINITE;
            d->warn.step = d->step;
            d->warn.link = coord_link(k);
            return;
        }
    }
    for (int k = 0; k < nq; k++) {
        if (fabs(d->qd[k]) > m->runaway_speed) {
            d->warn.code = SK_WARN_RUNAWAY;
            d->warn.step = d->step;
            d->warn.link = coord_link(k);
            return;
        }
    }
}

/* Semi-implicit (symplectic) Euler: qd += h qdd(q, qd); q += h qd(new). */
static void step_euler(const sk_model *m, sk_data *d, double h)
{
    const int nq = m->n + 2;
    sk__forward_at(m, d->ws, d->q, d->qd, d->tau, d->fext, d->ffric, d->qdd);
    for (int k = 0; k < nq; k++) {
        d->qd[k] += h * d->qdd[k];
        d->q[k] += h * d->qd[k];
    }
}

/* Linearly implicit Euler in the friction, one step of h from (q, v) into (qo, vo):
 * (M + h J^T D J) a = F(q, v), the friction's slope D taken at (q, v); vo = v + h a;
 * qo = q + h vo.  Without friction it is semi-implicit Euler.  ffric (or NULL) gets the
 * friction at (q, v). */
static void lin_implicit(const sk_model *m, sk_data *d, const double *q, const double *v,
                         double h, double *ffric, double *acc, double *qo, double *vo)
{
    const int nq = m->n + 2;
    sk__forward_implicit(m, d->ws, q, v, d->tau, d->fext, h, ffric, acc);
    for (int k = 0; k < nq; k++) {
        vo[k] = v[k] + h * acc[k];
        qo[k] = q[k] + h * vo[k];
    }
}

/* IMPLICIT: lin_implicit extrapolated (Richardson): two steps of h/2 give (qa, va), one
 * of h gives (qb, vb); the step's result is 2 (qa, va) - (qb, vb), second order, and
 * still damps the friction's stiff modes (amplification 2 / (1 + z/2)^2 - 1 / (1 + z) for
 * a damper of rate z / h, within (-0.04, 1) for every z > 0). */
static void step_implicit(const sk_model *m, sk_data *d, double h)
{
    sk_workspace *ws = d->ws;
    const int nq = m->n + 2;
    double *q0 = ws->q0, *v0 = ws->qd0, *qa = ws->qs, *va = ws->qds;
    double *qb = ws->dq, *vb = ws->dqd, *acc = ws->acc;
    for (int k = 0; k < nq; k++) {
        q0[k] = d->q[k];
        v0[k] = d->qd[k];
    }
    /* the first half step and the step of h both start at (q0, v0): one pass solves both
     * (the accelerations of h land in vb first) */
    sk__forward_implicit_pair(m, ws, q0, v0, d->tau, d->fext, 0.5 * h, h, d->ffric, acc, vb);
    for (int k = 0; k < nq; k++) {
        va[k] = v0[k] + (0.5 * h) * acc[k];
        qa[k] = q0[k] + (0.5 * h) * va[k];
        vb[k] = v0[k] + h * vb[k];
        qb[k] = q0[k] + h * vb[k];
    }
    lin_implicit(m, d, qa, va, 0.5 * h, NULL, acc, qa, va);
    const double inv_h = 1.0 / h;
    for (int k = 0; k < nq; k++) {
        const double q = 2.0 * qa[k] - qb[k], v = 2.0 * va[k] - vb[k];
        d->qdd[k] = (v - v0[k]) * inv_h;
        d->q[k] = q;
        d->qd[k] = v;
    }
}

/* Classic RK4 on y = (q, qd), inputs held; d->qdd and d->ffric keep the first stage. */
static void step_rk4(const sk_model *m, sk_data *d, double h)
{
    sk_workspace *ws = d->ws;
    const int nq = m->n + 2;
    const double h2 = 0.5 * h;
    double *q0 = ws->q0, *v0 = ws->qd0, *qs = ws->qs, *vs = ws->qds;
    double *dq = ws->dq, *dv = ws->dqd, *acc = ws->acc;

    for (int k = 0; k < nq; k++) {
        q0[k] = d->q[k];
        v0[k] = d->qd[k];
    }
    sk__forward_at(m, ws, q0, v0, d->tau, d->fext, d->ffric, d->qdd); /* k1 */
    for (int k = 0; k < nq; k++) {
        dq[k] = v0[k];
        dv[k] = d->qdd[k];
        qs[k] = q0[k] + h2 * v0[k];
        vs[k] = v0[k] + h2 * d->qdd[k];
    }
    sk__forward_at(m, ws, qs, vs, d->tau, d->fext, NULL, acc); /* k2 */
    for (int k = 0; k < nq; k++) {
        const double v = vs[k];
        dq[k] += 2.0 * v;
        dv[k] += 2.0 * acc[k];
        qs[k] = q0[k] + h2 * v;
        vs[k] = v0[k] + h2 * acc[k];
    }
    sk__forward_at(m, ws, qs, vs, d->tau, d->fext, NULL, acc); /* k3 */
    for (int k = 0; k < nq; k++) {
        const double v = vs[k];
        dq[k] += 2.0 * v;
        dv[k] += 2.0 * acc[k];
        qs[k] = q0[k] + h * v;
        vs[k] = v0[k] + h * acc[k];
    }
    sk__forward_at(m, ws, qs, vs, d->tau, d->fext, NULL, acc); /* k4 */
    const double h6 = h / 6.0;
    for (int k = 0; k < nq; k++) {
        d->q[k] = q0[k] + h6 * (dq[k] + vs[k]);
        d->qd[k] = v0[k] + h6 * (dv[k] + acc[k]);
    }
}

sk_status sk_step(const sk_model *m, sk_data *d, double h, sk_integrator integ)
{
    if (integ == SK_ROSENBROCK) {
        /* it checks the state as it writes it: check_state only to find what it saw */
        const int ok =
            sk__step_rosenbrock(m, d->ws, d->q, d->qd, d->tau, d->fext, h, d->ffric, d->qdd);
        d->t += h;
        d->step++;
        if (!ok)
            check_state(m, d);
        return d->warn.code;
    }
    if (integ == SK_EULER)
        step_euler(m, d, h);
    else if (integ == SK_IMPLICIT)
        step_implicit(m, d, h);
    else
        step_rk4(m, d, h);
    d->t += h;
    d->step++;
    check_state(m, d);
    return d->warn.code;
}
