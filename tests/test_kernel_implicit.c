/* test_kernel_implicit.c: the friction-implicit forward dynamics (sk_forward_damped) against
 * the dense reference, and the SK_IMPLICIT step: order, stiff Coulomb stop, energy. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "kernel_test_util.h"
#include "ref_dynamics.h"
#include "snake/kernel.h"

/* Residual of M (a_explicit - a) = h C a, relative to |M a_explicit|.  M comes from the
 * dense reference, C a = -d/de Q_fric(q, qd + e a) at e = 0 by a central difference of the
 * friction's generalized force (the friction law itself is tested elsewhere); the
 * difference's truncation error is (e |a|)^2 f''' / 6 with slips of a few v_eps, about
 * 1e-8 relative at the chosen e, and both solves are exact up to rounding. */
#define DAMPED_REL_TOL 1e-6
#define FD_REL_STEP 1e-5 /* e |a| as a fraction of v_eps */
/* Observed order log2(e(h)/e(h/2)) of SK_IMPLICIT within 0.3 of 2 (a first order
 * method shows 1, so the test separates them). */
#define IMPLICIT_ORDER_TOL 0.3
/* Coulomb stop distance v0^2/(2 mu g) within 1 % at h = 2 ms, eight times RK4's default
 * step: the friction's slope mu g / v_eps = 4.9e3 1/s makes h times it ~10. */
#define STOP_REL_TOL 0.01
#define STOP_V0 0.5
#define STIFF_H 2e-3
/* Frictionless, torque-free chain, 10 s at h = 1 ms: kinetic energy within 1e-4
 * relative (second-order drift; measured 1.6e-5, docs/kernel-step.md). */
#define ENERGY_REL_TOL 1e-4
#define SK_MAX_TEST_Q 10 /* coordinates of the largest chain of the composition test */

/* Generalized force of the link wrenches w (3N): with qd = 0 and tau = 0 the reference
 * solves M qdd = Q(w), so Q = M qdd. */
static void gen_force(const sk_model *m, const double *q, const double *M, const double *w,
                      double *Q)
{
    const int nq = m->n + 2;
    double zero[SK_MIN_LINKS + 64] = {0}, qdd[66];
    assert_int_equal(ref_forward(m->n, m->mass, m->half_len, m->inertia, q, zero, zero, w, qdd), 0);
    for (int r = 0; r < nq; r++) {
        Q[r] = 0.0;
        for (int c = 0; c < nq; c++)
            Q[r] += M[r * nq + c] * qdd[c];
    }
}

static void check_damped(sk_friction fr, int n, double h, uint64_t seed)
{
    sk_model *m = sk_model_new(n);
    m->friction = fr;
    assert_int_equal(sk_model_finish(m, NULL, 0), 0);
    sk_data *d = sk_data_new(m);
    const int nq = n + 2;
    double M[66 * 66], a_exp[66], a[66], qd0[66], fp[3 * 64], fm[3 * 64], Qp[66], Qm[66];
    double worst = 0.0;
    uint64_t rng = seed;
    for (int trial = 0; trial < 20; trial++) {
        /* slips from a fraction of v_eps up to many: both the stiff and the saturated part */
        const double vs = m->v_eps * (trial % 2 ? 0.5 : 30.0);
        for (int k = 0; k < nq; k++) {
            d->q[k] = kt_uniform(&rng, -0.6, 0.6);
            d->qd[k] = vs * kt_uniform(&rng, -1.0, 1.0) / (k < 2 ? 1.0 : 0.1);
        }
        for (int j = 0; j < n - 1; j++)
            d->tau[j] = kt_uniform(&rng, -0.05, 0.05);
        for (int k = 0; k < 3 * n; k++)
            d->fext[k] = kt_uniform(&rng, -0.02, 0.02);
        sk_forward(m, d);
        memcpy(a_exp, d->qdd, sizeof(double) * nq);
        sk_forward_damped(m, d, h);
        memcpy(a, d->qdd, sizeof(double) * nq);
        ref_mass_matrix(n, m->mass, m->half_len, m->inertia, d->q, M);
        /* C a by central differences of the friction's generalized force */
        memcpy(qd0, d->qd, sizeof(double) * nq);
        const double e = FD_REL_STEP * m->v_eps / (kt_norm2(a, nq) + 1e-300);
        for (int k = 0; k < nq; k++) d->qd[k] = qd0[k] + e * a[k];
        sk_friction_eval(m, d);
        memcpy(fp, d->ffric, sizeof(double) * 3 * n);
        for (int k = 0; k < nq; k++) d->qd[k] = qd0[k] - e * a[k];
        sk_friction_eval(m, d);
        memcpy(fm, d->ffric, sizeof(double) * 3 * n);
        memcpy(d->qd, qd0, sizeof(double) * nq);
        gen_force(m, d->q, M, fp, Qp);
        gen_force(m, d->q, M, fm, Qm);
        double res[66], scale[66];
        for (int r = 0; r < nq; r++) {
            double lhs = 0.0, ma = 0.0;
            for (int c = 0; c < nq; c++) {
                lhs += M[r * nq + c] * (a_exp[c] - a[c]);
                ma += M[r * nq + c] * a_exp[c];
            }
            const double hca = -h * (Qp[r] - Qm[r]) / (2.0 * e);
            res[r] = lhs - hca;
            scale[r] = ma;
        }
        const double rel = kt_norm2(res, nq) / kt_norm2(scale, nq);
        worst = fmax(worst, rel);
        /* near sticking the damping changes a (the test is not satisfied by a = a_exp) */
        if (trial % 2 || fr == SK_FRICTION_VISCOUS)
            assert_true(kt_diff2(a, a_exp, nq) > 1e-3 * kt_norm2(a_exp, nq));
    }
    printf("# damped forward, friction %d, N = %d, h = %g: worst residual %.2e\n", (int)fr, n, h,
           worst);
    assert_true(worst <= DAMPED_REL_TOL);
    sk_data_free(d);
    sk_model_free(m);
}

static void test_damped_forward(void **st)
{
    (void)st;
    check_damped(SK_FRICTION_COULOMB, 2, 2e-3, 11);
    check_damped(SK_FRICTION_COULOMB, 6, 2e-3, 12);
    check_damped(SK_FRICTION_COULOMB, 17, 1e-3, 13);
    check_damped(SK_FRICTION_VISCOUS, 6, 0.05, 14);
}

/* h = 0 and no friction give sk_forward's accelerations. */
static void test_damped_reduces(void **st)
{
    (void)st;
    for (int fr = 0; fr < 3; fr++) {
        sk_model *m = sk_model_new(6);
        m->friction = (sk_friction)fr;
        sk_data *d = sk_data_new(m);
        uint64_t rng = 5;
        for (int k = 0; k < 8; k++) {
            d->q[k] = kt_uniform(&rng, -0.5, 0.5);
            d->qd[k] = kt_uniform(&rng, -0.01, 0.01);
        }
        for (int j = 0; j < 5; j++) d->tau[j] = 0.01 * j;
        double a[8];
        sk_forward(m, d);
        memcpy(a, d->qdd, sizeof a);
        sk_forward_damped(m, d, fr == SK_FRICTION_NONE ? 1e-3 : 0.0);
        assert_true(kt_diff2(a, d->qdd, 8) <= 1e-14 * kt_norm2(a, 8));
        sk_data_free(d);
        sk_model_free(m);
    }
}

/* Final state after T with step h from a bent state, constant torques, viscous friction
 * (smooth, so the order shows). */
static void run_smooth(int nsteps, double T, sk_integrator integ, double *out)
{
    sk_model *m = sk_model_new(6);
    m->friction = SK_FRICTION_VISCOUS;
    sk_data *d = sk_data_new(m);
    for (int i = 0; i < 6; i++) {
        d->q[2 + i] = 0.4 * sin(1.3 * i);
        d->qd[2 + i] = 1.0 + 0.3 * cos(2.1 * i);
    }
    d->qd[0] = 0.05;
    for (int j = 0; j < m->n - 1; j++) d->tau[j] = 0.02 * (j - 2);
    const double h = T / nsteps;
    for (int k = 0; k < nsteps; k++) sk_step(m, d, h, integ);
    memcpy(out, d->q, 8 * sizeof(double));
    memcpy(out + 8, d->qd, 8 * sizeof(double));
    sk_data_free(d);
    sk_model_free(m);
}

static void test_implicit_order(void **st)
{
    (void)st;
    const double T = 0.5;
    double ref[16], y[16], prev = 0.0;
    run_smooth(12800, T, SK_RK4, ref);
    for (int r = 0; r < 4; r++) {
        const int ns = 100 << r;
        run_smooth(ns, T, SK_IMPLICIT, y);
        double e = 0.0;
        for (int k = 0; k < 16; k++) e = fmax(e, fabs(y[k] - ref[k]));
        if (r > 0) {
            const double order = log2(prev / e);
            printf("# implicit h=%.3g ms: error %.3e, observed order %.3f\n", 1e3 * T / ns, e,
                   order);
            assert_true(fabs(order - 2.0) <= IMPLICIT_ORDER_TOL);
        }
        prev = e;
    }
}

/* One SK_IMPLICIT step (which solves its first half step and its full step in one
 * two-lane pass) against the same extrapolation composed from sk_forward_damped calls, bit
 * for bit:
 * Coulomb and viscous friction, with link wrenches, random bent and moving states. */
static void test_implicit_step_composition(void **st)
{
    (void)st;
    uint32_t seed = 12345u;
    for (int fr = 0; fr < 2; fr++)
        for (int trial = 0; trial < 50; trial++) {
            const int n = 2 + trial % 7, nq = n + 2;
            sk_model *m = sk_model_new(n);
            m->friction = fr ? SK_FRICTION_VISCOUS : SK_FRICTION_COULOMB;
            sk_data *d = sk_data_new(m), *r = sk_data_new(m);
            for (int k = 0; k < nq; k++) {
                seed = seed * 1664525u + 1013904223u;
                d->q[k] = ((double)(seed >> 8) / 16777216.0 - 0.5) * 2.0;
                seed = seed * 1664525u + 1013904223u;
                d->qd[k] = ((double)(seed >> 8) / 16777216.0 - 0.5) * 0.02; /* a few v_eps */
            }
            for (int j = 0; j < n - 1; j++) d->tau[j] = 0.01 * (j - 1);
            for (int k = 0; k < 3 * n; k++) d->fext[k] = 0.001 * (k % 5) - 0.002;
            const double h = 2e-3;
            double q0[SK_MAX_TEST_Q], v0[SK_MAX_TEST_Q], qa[SK_MAX_TEST_Q], va[SK_MAX_TEST_Q];
            double qb[SK_MAX_TEST_Q], vb[SK_MAX_TEST_Q], ff[3 * SK_MAX_TEST_Q];
            memcpy(q0, d->q, nq * sizeof(double));
            memcpy(v0, d->qd, nq * sizeof(double));
            memcpy(r->tau, d->tau, (n - 1) * sizeof(double));
            memcpy(r->fext, d->fext, 3 * n * sizeof(double));
            /* two half steps */
            memcpy(r->q, q0, nq * sizeof(double));
            memcpy(r->qd, v0, nq * sizeof(double));
            sk_forward_damped(m, r, 0.5 * h);
            memcpy(ff, r->ffric, 3 * n * sizeof(double));
            for (int k = 0; k < nq; k++) {
                va[k] = v0[k] + 0.5 * h * r->qdd[k];
                qa[k] = q0[k] + 0.5 * h * va[k];
            }
            memcpy(r->q, qa, nq * sizeof(double));
            memcpy(r->qd, va, nq * sizeof(double));
            sk_forward_damped(m, r, 0.5 * h);
            for (int k = 0; k < nq; k++) {
                va[k] = va[k] + 0.5 * h * r->qdd[k];
                qa[k] = qa[k] + 0.5 * h * va[k];
            }
            /* one full step */
            memcpy(r->q, q0, nq * sizeof(double));
            memcpy(r->qd, v0, nq * sizeof(double));
            sk_forward_damped(m, r, h);
            for (int k = 0; k < nq; k++) {
                vb[k] = v0[k] + h * r->qdd[k];
                qb[k] = q0[k] + h * vb[k];
            }
            sk_step(m, d, h, SK_IMPLICIT);
            const double inv_h = 1.0 / h;
            for (int k = 0; k < nq; k++) {
                const double q = 2.0 * qa[k] - qb[k], v = 2.0 * va[k] - vb[k];
                const double a = (v - v0[k]) * inv_h;
                assert_memory_equal(&d->q[k], &q, sizeof q);
                assert_memory_equal(&d->qd[k], &v, sizeof v);
                assert_memory_equal(&d->qdd[k], &a, sizeof a);
            }
            assert_memory_equal(d->ffric, ff, 3 * n * sizeof(double));
            sk_data_free(d);
            sk_data_free(r);
            sk_model_free(m);
        }
}

/* A 2-link rod launched along or across its axis stops after v0^2 / (2 mu g). */
static void test_implicit_stiff_stop(void **st)
{
    (void)st;
    for (int across = 0; across < 2; across++) {
        sk_model *m = sk_model_new(2);
        sk_data *d = sk_data_new(m);
        d->qd[across] = STOP_V0;
        const double mu = across ? m->mu_n[0] : m->mu_t[0];
        const double tstop = STOP_V0 / (mu * m->gravity);
        const long steps = lround(4.0 * tstop / STIFF_H);
        double vmin = 0.0;
        for (long k = 0; k < steps; k++) {
            assert_int_equal(sk_step(m, d, STIFF_H, SK_IMPLICIT), SK_OK);
            vmin = fmin(vmin, d->qd[across]);
        }
        const double dist = d->q[across], expect = STOP_V0 * STOP_V0 / (2.0 * mu * m->gravity);
        printf("# implicit h = %g ms, %s: stop %.6f m (expected %.6f, %+.2e), least speed "
               "%.2e m/s\n",
               1e3 * STIFF_H, across ? "across" : "along", dist, expect, dist / expect - 1.0, vmin);
        assert_true(fabs(dist / expect - 1.0) <= STOP_REL_TOL);
        assert_true(vmin > -m->v_eps); /* it stops; it does not bounce back */
        assert_true(fabs(d->qd[across]) < 1e-3 * STOP_V0);
        sk_data_free(d);
        sk_model_free(m);
    }
}

static void test_implicit_energy(void **st)
{
    (void)st;
    sk_model *m = sk_model_new(6);
    m->friction = SK_FRICTION_NONE;
    sk_data *d = sk_data_new(m);
    for (int i = 0; i < 6; i++) {
        d->q[2 + i] = 0.4 * sin(1.3 * i);
        d->qd[2 + i] = 1.0 + 0.3 * cos(2.1 * i);
    }
    const double e0 = sk_kinetic_energy(m, d);
    double dev = 0.0;
    for (int k = 0; k < 10000; k++) {
        assert_int_equal(sk_step(m, d, 1e-3, SK_IMPLICIT), SK_OK);
        dev = fmax(dev, fabs(sk_kinetic_energy(m, d) / e0 - 1.0));
    }
    printf("# implicit, no friction, 10 s at 1 ms: kinetic energy deviation %.2e\n", dev);
    assert_true(dev <= ENERGY_REL_TOL);
    sk_data_free(d);
    sk_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_damped_forward),
        cmocka_unit_test(test_damped_reduces),
        cmocka_unit_test(test_implicit_order),
        cmocka_unit_test(test_implicit_step_composition),
        cmocka_unit_test(test_implicit_stiff_stop),
        cmocka_unit_test(test_implicit_energy),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
