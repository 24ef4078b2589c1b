/* test_kernel_rosenbrock.c: the SK_ROSENBROCK step (two-stage Rosenbrock W-method on the
 * velocities at the step's midpoint position): its stages against sk_forward_damped, its
 * order, its damping of a stiff damper against ROS2's stability function, the Coulomb stop
 * and the energy with friction off. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "kernel_test_util.h"
#include "snake/kernel.h"

#define GAMMA 0.29289321881345247560 /* 1 - 1/sqrt(2): the kernel's choice of the two L-stable ones */
/* The step against its composition from sk_forward_damped calls: the same linear systems
 * solved by two codes (aba_run and the Rosenbrock passes) and centre velocities from the
 * diagnostics (libm's sin/cos, within 2.2e-16 of the kernel's): rounding only, a few
 * hundred ulps of the state's scale at most. */
#define COMPOSE_REL_TOL 1e-12
/* Observed order log2(e(h)/e(h/2)) within 0.3 of 2 (first order shows 1). */
#define ORDER_TOL 0.3
/* One step of a straight chain sliding along or across itself with viscous friction is
 * v1 = R(-h c/m) v0, R ROS2's stability function, and it does not turn: rounding only
 * (it grows with h lambda, the damping's weight against the mass, in the solve). */
#define DAMPER_REL_TOL 1e-12
/* Coulomb stop distance v0^2/(2 mu g) within 1 % at h = 2 ms (h times the friction's slope
 * mu g / v_eps = 4.9e3 1/s is about 10), as test_kernel_implicit asks of SK_IMPLICIT. */
#define STOP_REL_TOL 0.01
#define STOP_V0 0.5
#define STIFF_H 2e-3
/* Frictionless, torque-free chain, 10 s at h = 1 ms: kinetic energy within 1e-4 relative
 * (a second-order drift; docs/kernel-step.md records the figure). */
#define ENERGY_REL_TOL 1e-4
#define MAXQ 12

/* The Rosenbrock step of h from (q0, v0) with viscous friction, composed from public calls:
 * k1 = sk_forward_damped(g h) at (q_m, v0), q_m = q0 + h v0 / 2; v2 = v0 + h k1;
 * k2' = sk_forward_damped(g h) at (q_m, v2) with the extra centre forces 2 g C (v_c2 - v_c1),
 * C = R diag(c_t, c_n) R^T (viscous: the damping does not depend on the velocity);
 * v1 = v0 + h (k1 + k2') / 2, q1 = q0 + h (v0 + v1) / 2. */
static void compose(const sk_model *m, sk_data *r, const double *q0, const double *v0,
                    const double *fext, double h, double *q1, double *v1)
{
    const int n = m->n, nq = n + 2;
    double k1[MAXQ], k2[MAXQ], vc1[2 * MAXQ], vc2[2 * MAXQ];
    for (int k = 0; k < nq; k++) {
        r->q[k] = q0[k] + 0.5 * h * v0[k];
        r->qd[k] = v0[k];
    }
    memcpy(r->fext, fext, 3 * n * sizeof(double));
    sk_forward_damped(m, r, GAMMA * h);
    memcpy(k1, r->qdd, nq * sizeof(double));
    sk_link_centres(m, r, NULL, vc1);
    for (int k = 0; k < nq; k++) r->qd[k] = v0[k] + h * k1[k];
    sk_link_centres(m, r, NULL, vc2);
    for (int i = 0; i < n; i++) {
        const double th = r->q[2 + i], c = cos(th), s = sin(th);
        const double dx = vc2[2 * i] - vc1[2 * i], dy = vc2[2 * i + 1] - vc1[2 * i + 1];
        const double dt = c * dx + s * dy, dn = -s * dx + c * dy; /* along, across */
        const double ft = 2.0 * GAMMA * m->c_t[i] * dt, fn = 2.0 * GAMMA * m->c_n[i] * dn;
        r->fext[3 * i + 1] += ft * c - fn * s;
        r->fext[3 * i + 2] += ft * s + fn * c;
    }
    sk_forward_damped(m, r, GAMMA * h);
    memcpy(k2, r->qdd, nq * sizeof(double));
    for (int k = 0; k < nq; k++) {
        v1[k] = v0[k] + 0.5 * h * (k1[k] + k2[k]);
        q1[k] = q0[k] + 0.5 * h * (v0[k] + v1[k]);
    }
}

static void test_rosenbrock_composition(void **st)
{
    (void)st;
    uint64_t rng = 77;
    double worst = 0.0;
    for (int trial = 0; trial < 40; trial++) {
        const int n = 2 + trial % 9, nq = n + 2;
        sk_model *m = sk_model_new(n);
        m->friction = SK_FRICTION_VISCOUS;
        for (int i = 0; i < n; i++) { /* links that differ */
            m->mass[i] = kt_uniform(&rng, 0.05, 0.2);
            m->half_len[i] = kt_uniform(&rng, 0.04, 0.12);
            m->c_t[i] = kt_uniform(&rng, 0.01, 0.5);
            m->c_n[i] = kt_uniform(&rng, 0.1, 5.0);
        }
        assert_int_equal(sk_model_finish(m, NULL, 0), 0);
        sk_data *d = sk_data_new(m), *r = sk_data_new(m);
        double q0[MAXQ], v0[MAXQ], q1[MAXQ], v1[MAXQ], fext[3 * MAXQ];
        for (int k = 0; k < nq; k++) {
            q0[k] = kt_uniform(&rng, -1.0, 1.0);
            v0[k] = kt_uniform(&rng, -0.5, 0.5);
        }
        for (int k = 0; k < 3 * n; k++) fext[k] = trial % 3 ? kt_uniform(&rng, -0.02, 0.02) : 0.0;
        for (int j = 0; j < n - 1; j++) d->tau[j] = r->tau[j] = kt_uniform(&rng, -0.05, 0.05);
        const double h = trial % 2 ? 2e-3 : 0.05;
        compose(m, r, q0, v0, fext, h, q1, v1);
        memcpy(d->q, q0, nq * sizeof(double));
        memcpy(d->qd, v0, nq * sizeof(double));
        memcpy(d->fext, fext, 3 * n * sizeof(double));
        assert_int_equal(sk_step(m, d, h, SK_ROSENBROCK), SK_OK);
        const double sq = kt_norm2(q1, nq), sv = kt_norm2(v1, nq);
        const double eq = kt_diff2(d->q, q1, nq) / sq, ev = kt_diff2(d->qd, v1, nq) / sv;
        worst = fmax(worst, fmax(eq, ev));
        assert_true(eq <= COMPOSE_REL_TOL && ev <= COMPOSE_REL_TOL);
        /* d->qdd is the step's mean acceleration */
        for (int k = 0; k < nq; k++)
            assert_true(fabs(d->qdd[k] - (v1[k] - v0[k]) / h) <= 1e-9 * (sv / h));
        sk_data_free(d);
        sk_data_free(r);
        sk_model_free(m);
    }
    printf("# rosenbrock step against its composition from sk_forward_damped: worst relative "
           "difference %.2e\n", worst);
}

/* Final state after T with step h from a bent state, constant torques, viscous friction
 * (smooth, so the order shows), as test_kernel_implicit's. */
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

static void test_rosenbrock_order(void **st)
{
    (void)st;
    const double T = 0.5;
    double ref[16], y[16], prev = 0.0;
    run_smooth(12800, T, SK_RK4, ref);
    for (int r = 0; r < 4; r++) {
        const int ns = 200 << r;
        run_smooth(ns, T, SK_ROSENBROCK, y);
        double e = 0.0;
        for (int k = 0; k < 16; k++) e = fmax(e, fabs(y[k] - ref[k]));
        if (r > 0) {
            const double order = log2(prev / e);
            printf("# rosenbrock h=%.3g ms: error %.3e, observed order %.3f\n", 1e3 * T / ns, e,
                   order);
            assert_true(fabs(order - 2.0) <= ORDER_TOL);
        }
        prev = e;
    }
}

/* ROS2's stability function for y' = z y / h (z = -h lambda): (1 + (1 - 2g) z +
 * (g^2 - 2g + 1/2) z^2) / (1 - g z)^2; with g = 1 -+ 1/sqrt 2 the z^2 term vanishes, so
 * R -> 0 as z -> -inf (L-stable; for g = 1 - 1/sqrt 2, |R| < 0.21 beyond z = -2.4). */
static double ros2_r(double z)
{
    return (1.0 + (1.0 - 2.0 * GAMMA) * z + (GAMMA * GAMMA - 2.0 * GAMMA + 0.5) * z * z) /
           ((1.0 - GAMMA * z) * (1.0 - GAMMA * z));
}

static void test_rosenbrock_damper(void **st)
{
    (void)st;
    const double hs[] = {1e-4, 1e-3, 1e-2, 0.1, 1.0, 100.0};
    for (int across = 0; across < 2; across++)
        for (size_t j = 0; j < sizeof hs / sizeof hs[0]; j++) {
            sk_model *m = sk_model_new(4);
            m->friction = SK_FRICTION_VISCOUS;
            sk_data *d = sk_data_new(m);
            const double v0 = 0.3, h = hs[j];
            d->qd[across] = v0;
            const double lambda = (across ? m->c_n[0] : m->c_t[0]) / m->mass[0];
            assert_int_equal(sk_step(m, d, h, SK_ROSENBROCK), SK_OK);
            const double expect = ros2_r(-h * lambda) * v0;
            printf("# rosenbrock damper %s, h lambda = %.3g: v1/v0 %.12f (R %.12f)\n",
                   across ? "across" : "along", h * lambda, d->qd[across] / v0, expect / v0);
            assert_true(fabs(d->qd[across] - expect) <= DAMPER_REL_TOL * v0 * (1.0 + h * lambda));
            assert_true(fabs(d->qd[1 - across]) <= DAMPER_REL_TOL * v0);
            double wmax = 0.0;
            for (int i = 0; i < 4; i++) wmax = fmax(wmax, fabs(d->qd[2 + i]));
            printf("#   largest link rate %.2e rad/s\n", wmax);
            assert_true(wmax <= DAMPER_REL_TOL * v0 * (1.0 + h * lambda));
            sk_data_free(d);
            sk_model_free(m);
        }
    /* far into the stiff range the amplification is below 1e-3: it damps */
    assert_true(fabs(ros2_r(-1e4)) < 1e-3);
}

/* A 2-link rod launched along or across its axis stops after v0^2 / (2 mu g). */
static void test_rosenbrock_stiff_stop(void **st)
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
            assert_int_equal(sk_step(m, d, STIFF_H, SK_ROSENBROCK), SK_OK);
            vmin = fmin(vmin, d->qd[across]);
        }
        const double dist = d->q[across], expect = STOP_V0 * STOP_V0 / (2.0 * mu * m->gravity);
        printf("# rosenbrock h = %g ms, %s: stop %.6f m (expected %.6f, %+.2e), least speed "
               "%.2e m/s\n",
               1e3 * STIFF_H, across ? "across" : "along", dist, expect, dist / expect - 1.0, vmin);
        assert_true(fabs(dist / expect - 1.0) <= STOP_REL_TOL);
        assert_true(vmin > -m->v_eps); /* it stops; it does not bounce back */
        assert_true(fabs(d->qd[across]) < 1e-3 * STOP_V0);
        sk_data_free(d);
        sk_model_free(m);
    }
}

static void test_rosenbrock_energy(void **st)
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
        assert_int_equal(sk_step(m, d, 1e-3, SK_ROSENBROCK), SK_OK);
        dev = fmax(dev, fabs(sk_kinetic_energy(m, d) / e0 - 1.0));
    }
    printf("# rosenbrock, no friction, 10 s at 1 ms: kinetic energy deviation %.2e\n", dev);
    assert_true(dev <= ENERGY_REL_TOL);
    sk_data_free(d);
    sk_model_free(m);
}

/* A non-finite input is reported by the step, as for the other integrators. */
static void test_rosenbrock_warns(void **st)
{
    (void)st;
    sk_model *m = sk_model_new(6);
    sk_data *d = sk_data_new(m);
    d->tau[2] = NAN;
    assert_int_equal(sk_step(m, d, 1e-3, SK_ROSENBROCK), SK_WARN_NONFINITE);
    sk_reset(m, d);
    d->qd[0] = 2e3; /* beyond runaway_speed */
    assert_int_equal(sk_step(m, d, 1e-3, SK_ROSENBROCK), SK_WARN_RUNAWAY);
    sk_data_free(d);
    sk_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rosenbrock_composition),
        cmocka_unit_test(test_rosenbrock_order),
        cmocka_unit_test(test_rosenbrock_damper),
        cmocka_unit_test(test_rosenbrock_stiff_stop),
        cmocka_unit_test(test_rosenbrock_energy),
        cmocka_unit_test(test_rosenbrock_warns),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
