/* test_kernel_aba.c: the articulated-body algorithm against the independent O(N^3)
 * Lagrangian reference (tests/ref/), on random models, states, torques and forces. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "kernel_test_util.h"
#include "ref_aba6d.h"
#include "ref_dynamics.h"
#include "snake/kernel.h"
#include "../kernel/src/sk_sincos.h" /* the kernel's inline sine/cosine */

/* Relative 2-norm error allowed between ABA and the Cholesky solve: both are backward
 * stable, so the difference is a few cond(M) * 1e-16; cond(M) of a crumpled 64-link
 * chain with random links stays below ~1e6 in these states. */
#define ABA_REL_TOL 1e-9
/* Random states per link count (the issue asks for at least 1000). */
#define ABA_STATES 1000
/* sk_forward's fused friction must equal sk_friction_eval's to rounding (same formula,
 * same operands): a few ulps of the friction force mu m g ~ 0.5 N. */
#define FRIC_ABS_TOL 1e-14

static sk_model *random_model(int n, uint64_t *rng)
{
    sk_model *m = kt_random_model(n, rng, 0, SK_FRICTION_COULOMB);
    assert_non_null(m);
    return m;
}

/* ABA alone (sk_aba, wext = fext) and sk_forward with Coulomb friction (reference gets
 * fext + friction) against the reference. */
static void check_links(int n, uint64_t seed)
{
    uint64_t rng = seed;
    sk_model *m = random_model(n, &rng);
    sk_data *d = sk_data_new(m);
    assert_non_null(d);
    const int nq = n + 2;
    double *ref = malloc((size_t)nq * sizeof(double));
    double *qdd = malloc((size_t)nq * sizeof(double));
    double *wt = malloc((size_t)(3 * n) * sizeof(double));
    double *fr = malloc((size_t)(3 * n) * sizeof(double));
    double worst = 0.0, worst_fric = 0.0, worst6 = 0.0;
    for (int s = 0; s < ABA_STATES; s++) {
        kt_random_state(m, d, &rng);
        sk_aba(m, d->ws, d->q, d->qd, d->tau, d->fext, qdd);
        assert_int_equal(ref_forward(n, m->mass, m->half_len, m->inertia, d->q, d->qd, d->tau,
                                     d->fext, ref),
                         0);
        const double e = kt_diff2(qdd, ref, nq) / kt_norm2(ref, nq);
        if (e > worst)
            worst = e;
        if (e > ABA_REL_TOL)
            fail_msg("N=%d state %d: ABA relative error %.3e > %.1e", n, s, e, ABA_REL_TOL);

        /* The paper's 6D form (tests/ref/ref_aba6d.c) on the same state. */
        assert_int_equal(ref_aba6d(n, m->mass, m->half_len, m->inertia, d->q, d->qd, d->tau,
                                   d->fext, ref),
                         0);
        const double e6 = kt_diff2(qdd, ref, nq) / kt_norm2(ref, nq);
        if (e6 > worst6)
            worst6 = e6;
        if (e6 > ABA_REL_TOL)
            fail_msg("N=%d state %d: planar ABA vs 6D ABA relative error %.3e", n, s, e6);

        /* With friction: sk_forward vs the reference fed the kernel's friction. */
        sk_forward(m, d);
        memcpy(fr, d->ffric, (size_t)(3 * n) * sizeof(double));
        sk_friction_eval(m, d);
        for (int k = 0; k < 3 * n; k++) {
            assert_true(fabs(fr[k] - d->ffric[k]) <= FRIC_ABS_TOL);
            wt[k] = d->fext[k] + fr[k];
        }
        assert_int_equal(
            ref_forward(n, m->mass, m->half_len, m->inertia, d->q, d->qd, d->tau, wt, ref), 0);
        const double ef = kt_diff2(d->qdd, ref, nq) / kt_norm2(ref, nq);
        if (ef > worst_fric)
            worst_fric = ef;
        if (ef > ABA_REL_TOL)
            fail_msg("N=%d state %d: forward+friction relative error %.3e", n, s, ef);
    }
    printf("# N=%d: %d states, max relative error vs Lagrangian/Cholesky %.2e, with friction "
           "%.2e, vs 6D ABA %.2e (tol %.0e)\n",
           n, ABA_STATES, worst, worst_fric, worst6, ABA_REL_TOL);
    free(ref);
    free(qdd);
    free(wt);
    free(fr);
    sk_data_free(d);
    sk_model_free(m);
}

static void test_aba_n2(void **st) { (void)st; check_links(2, 11); }
static void test_aba_n3(void **st) { (void)st; check_links(3, 12); }
static void test_aba_n6(void **st) { (void)st; check_links(6, 13); }
static void test_aba_n17(void **st) { (void)st; check_links(17, 14); }
static void test_aba_n64(void **st) { (void)st; check_links(64, 15); }

/* Friction direction and size on one sliding link of the paper's robot: a straight
 * chain moving along +x well above v_eps feels -mu_t m g sgn_eps(v) per link. */
static void test_friction_direction(void **st)
{
    (void)st;
    sk_model *m = sk_model_new(6);
    sk_data *d = sk_data_new(m);
    d->qd[0] = 0.3; /* along the links */
    sk_friction_eval(m, d);
    const double v = 0.3, s = v / sqrt(v * v + m->v_eps * m->v_eps);
    for (int i = 0; i < 6; i++) {
        assert_true(fabs(d->ffric[3 * i + 1] + m->mu_t[i] * m->mass[i] * m->gravity * s) <
                    FRIC_ABS_TOL);
        assert_true(fabs(d->ffric[3 * i + 2]) < FRIC_ABS_TOL);
    }
    d->qd[0] = 0.0;
    d->qd[1] = -0.3; /* across the links */
    sk_friction_eval(m, d);
    for (int i = 0; i < 6; i++) {
        assert_true(fabs(d->ffric[3 * i + 2] - m->mu_n[i] * m->mass[i] * m->gravity * s) <
                    FRIC_ABS_TOL);
        assert_true(fabs(d->ffric[3 * i + 1]) < FRIC_ABS_TOL);
    }
    sk_data_free(d);
    sk_model_free(m);
}

/* Ground friction at random states against eq. 3 written out here, apart from the kernel:
 * each link centre's velocity from the chain's kinematics (header of snake/kernel.h, libm
 * sine and cosine), split along e_t = (cos th, sin th) and e_n = (-sin th, cos th), and
 * f = -m g [mu_t sgn_eps(v_t) e_t + mu_n sgn_eps(v_n) e_n] (Coulomb) or
 * f = -[c_t v_t e_t + c_n v_n e_n] (viscous), no moment.  Random angles, rates and
 * velocities, a third of them slow (|v| ~ v_eps, where sgn_eps is steep).  Tolerance: the
 * kernel's sine and cosine differ from libm's by a few ulps; through sgn_eps's slope
 * 1/v_eps = 1e3 s/m that moves a 0.5 N force by well under 1e-11 N. */
#define FRIC_REF_TOL 1e-10
#define FRIC_REF_STATES 500

static void friction_reference(const sk_model *m, const double *q, const double *qd, double *f)
{
    const int n = m->n;
    double px = qd[0], py = qd[1]; /* velocity of the rear end of link i */
    for (int i = 0; i < n; i++) {
        const double th = q[2 + i], w = qd[2 + i], l = m->half_len[i];
        const double ct = cos(th), st = sin(th);
        const double vx = px - l * st * w, vy = py + l * ct * w; /* centre */
        const double vt = vx * ct + vy * st, vn = -vx * st + vy * ct;
        double ft, fn;
        if (m->friction == SK_FRICTION_COULOMB) {
            const double e2 = m->v_eps * m->v_eps, mg = m->mass[i] * m->gravity;
            ft = -m->mu_t[i] * mg * vt / sqrt(vt * vt + e2);
            fn = -m->mu_n[i] * mg * vn / sqrt(vn * vn + e2);
        } else {
            ft = -m->c_t[i] * vt;
            fn = -m->c_n[i] * vn;
        }
        f[3 * i] = 0.0;
        f[3 * i + 1] = ft * ct - fn * st;
        f[3 * i + 2] = ft * st + fn * ct;
        px -= 2.0 * l * st * w; /* to the front end */
        py += 2.0 * l * ct * w;
    }
}

static void check_friction_reference(sk_friction mode, int n, uint64_t seed)
{
    uint64_t rng = seed;
    sk_model *m = random_model(n, &rng);
    m->friction = mode;
    for (int i = 0; i < n; i++) {
        m->c_t[i] = kt_uniform(&rng, 0.1, 1.0);
        m->c_n[i] = kt_uniform(&rng, 1.0, 8.0);
    }
    char err[200];
    assert_int_equal(sk_model_finish(m, err, sizeof err), 0);
    sk_data *d = sk_data_new(m);
    assert_non_null(d);
    double *ref = malloc((size_t)(3 * n) * sizeof *ref);
    assert_non_null(ref);
    double worst = 0.0, fmax = 0.0;
    for (int s = 0; s < FRIC_REF_STATES; s++) {
        kt_random_state(m, d, &rng);
        if (s % 3 == 0) { /* slow: speeds of a few v_eps */
            const double k = 3.0 * m->v_eps;
            d->qd[0] *= k;
            d->qd[1] *= k;
            for (int i = 0; i < n; i++) d->qd[2 + i] *= k;
        }
        friction_reference(m, d->q, d->qd, ref);
        for (int pass = 0; pass < 2; pass++) {
            if (pass == 0) sk_friction_eval(m, d);
            else sk_forward(m, d); /* the fused friction of the first pass */
            for (int k = 0; k < 3 * n; k++) {
                const double e = fabs(d->ffric[k] - ref[k]);
                if (e > worst) worst = e;
                if (fabs(ref[k]) > fmax) fmax = fabs(ref[k]);
                if (!(e <= FRIC_REF_TOL))
                    fail_msg("%s N=%d state %d %s: ffric[%d] = %.15g, eq. 3 gives %.15g",
                             mode == SK_FRICTION_COULOMB ? "Coulomb" : "viscous", n, s,
                             pass ? "sk_forward" : "sk_friction_eval", k, d->ffric[k], ref[k]);
            }
        }
    }
    printf("# friction %s N=%d: %d states, max |error| vs eq. 3 %.2e N (forces up to %.2f N)\n",
           mode == SK_FRICTION_COULOMB ? "Coulomb" : "viscous", n, FRIC_REF_STATES, worst, fmax);
    free(ref);
    sk_data_free(d);
    sk_model_free(m);
}

static void test_friction_reference(void **st)
{
    (void)st;
    check_friction_reference(SK_FRICTION_COULOMB, 6, 21);
    check_friction_reference(SK_FRICTION_COULOMB, 17, 22);
    check_friction_reference(SK_FRICTION_VISCOUS, 6, 23);
    check_friction_reference(SK_FRICTION_VISCOUS, 3, 24);
}

/* The kernel's inline sincos against libm: a few ulps of values of magnitude <= 1
 * (Cephes' polynomials are within about 1 ulp on [-pi/4, pi/4], the reduction adds
 * at most an ulp of the reduced angle). */
#define SINCOS_ABS_TOL 4.5e-16
static void test_sincos(void **st)
{
    (void)st;
    uint64_t rng = 5;
    double worst = 0.0;
    for (int k = 0; k < 1000000; k++) {
        const double span = k < 500000 ? 4.0 : (k < 900000 ? 200.0 : 2.0e5);
        const double x = kt_uniform(&rng, -span, span);
        double s, c;
        sk_sincos(x, &s, &c);
        worst = fmax(worst, fmax(fabs(s - sin(x)), fabs(c - cos(x))));
    }
    printf("# sk_sincos vs libm on 1e6 angles up to 2e5 rad: max difference %.2e\n", worst);
    assert_true(worst <= SINCOS_ABS_TOL);
    double s, c;
    sk_sincos(NAN, &s, &c);
    assert_true(isnan(s) && isnan(c));
    sk_sincos(0.0, &s, &c);
    assert_true(s == 0.0 && c == 1.0);
}

/* The two-angle form (pass 1 of the ABA) must give exactly the one-angle form's values
 * (sk_friction_eval uses the latter): same operations per lane, quadrants applied by bit
 * masks.  Random angles, multiples of pi/4 (quadrant boundaries), signed zeros (bit for
 * bit, so even the sign of a zero must agree). */
static void test_sincos_pair(void **st)
{
    (void)st;
#if defined(__GNUC__)
    uint64_t rng = 11;
    int mismatches = 0;
    for (int k = 0; k < 200000; k++) {
        double x0, x1;
        if (k < 2000) {
            x0 = (k - 1000) * (3.14159265358979323846 / 4.0);
            x1 = -x0;
        } else {
            x0 = kt_uniform(&rng, -50.0, 50.0);
            x1 = kt_uniform(&rng, -1.0e5, 1.0e5);
        }
        if (k == 0) {
            x0 = 0.0;
            x1 = -0.0;
        }
        sk_sc_v2d vs, vc;
        sk_sincos_v2((sk_sc_v2d){x0, x1}, &vs, &vc);
        double s0, c0, s1, c1;
        sk_sincos(x0, &s0, &c0);
        sk_sincos(x1, &s1, &c1);
        const double l[4] = {vs[0], vc[0], vs[1], vc[1]}, o[4] = {s0, c0, s1, c1};
        mismatches += memcmp(l, o, sizeof l) != 0;
    }
    assert_int_equal(mismatches, 0);
#else
    skip();
#endif
}

/* Diagnostics against the reference Lagrangian: kinetic energy = qd^T M qd / 2, linear
 * momentum = the x, y rows of M qd; centres and their velocities against the chain
 * formula of kernel.h and a central difference along qd.  Relative to the size of the
 * quantity: rounding of sums of ~N terms. */
#define DIAG_REL_TOL 1e-12
/* Central difference of the centres with step 1e-6 s: truncation ~ |c'''| dt^2 ~ 1e-12,
 * rounding ~ 1e-16 / 1e-6 = 1e-10 m/s. */
#define DIAG_FD_TOL 1e-8
static void test_diagnostics(void **st)
{
    (void)st;
    uint64_t rng = 21;
    for (int n = 2; n <= 17; n += 5) {
        sk_model *m = random_model(n, &rng);
        sk_data *d = sk_data_new(m);
        const int nq = n + 2;
        double *M = malloc(sizeof(double) * (size_t)(nq * nq));
        double *xy = malloc(sizeof(double) * (size_t)(2 * n));
        double *vxy = malloc(sizeof(double) * (size_t)(2 * n));
        double *xp = malloc(sizeof(double) * (size_t)(2 * n));
        double *xm = malloc(sizeof(double) * (size_t)(2 * n));
        for (int s = 0; s < 50; s++) {
            kt_random_state(m, d, &rng);
            ref_mass_matrix(n, m->mass, m->half_len, m->inertia, d->q, M);
            double e = 0.0, p[2] = {0.0, 0.0};
            for (int r = 0; r < nq; r++)
                for (int c = 0; c < nq; c++) {
                    e += 0.5 * d->qd[r] * M[r * nq + c] * d->qd[c];
                    if (r < 2)
                        p[r] += M[r * nq + c] * d->qd[c];
                }
            const double ek = sk_kinetic_energy(m, d);
            assert_true(fabs(ek - e) <= DIAG_REL_TOL * e);
            double pk[2], lz, com[2], comd[2];
            sk_momentum(m, d, pk, &lz);
            const double pn = hypot(p[0], p[1]);
            assert_true(hypot(pk[0] - p[0], pk[1] - p[1]) <= DIAG_REL_TOL * pn + 1e-15);
            sk_com(m, d, com, comd);
            double mt = 0.0;
            for (int i = 0; i < n; i++)
                mt += m->mass[i];
            assert_true(hypot(comd[0] * mt - p[0], comd[1] * mt - p[1]) <= DIAG_REL_TOL * pn + 1e-15);
            /* centres: P1 + sum_{j<i} 2 l_j e_j + l_i e_i */
            sk_link_centres(m, d, xy, vxy);
            double px = d->q[0], py = d->q[1];
            for (int i = 0; i < n; i++) {
                const double th = d->q[2 + i], l = m->half_len[i];
                const double cx = px + l * cos(th), cy = py + l * sin(th);
                assert_true(fabs(xy[2 * i] - cx) < 1e-12 && fabs(xy[2 * i + 1] - cy) < 1e-12);
                px += 2.0 * l * cos(th);
                py += 2.0 * l * sin(th);
                double pose[3], vel[3];
                sk_link_pose(m, d, i, pose, vel);
                assert_true(pose[0] == xy[2 * i] && pose[1] == xy[2 * i + 1] &&
                            pose[2] == d->q[2 + i]);
                assert_true(vel[0] == vxy[2 * i] && vel[1] == vxy[2 * i + 1] &&
                            vel[2] == d->qd[2 + i]);
            }
            /* velocities: central difference of the centres along qd */
            const double dt = 1e-6;
            for (int k = 0; k < nq; k++)
                d->q[k] += dt * d->qd[k];
            sk_link_centres(m, d, xp, NULL);
            for (int k = 0; k < nq; k++)
                d->q[k] -= 2.0 * dt * d->qd[k];
            sk_link_centres(m, d, xm, NULL);
            for (int k = 0; k < nq; k++)
                d->q[k] += dt * d->qd[k];
            for (int i = 0; i < 2 * n; i++)
                assert_true(fabs((xp[i] - xm[i]) / (2.0 * dt) - vxy[i]) < DIAG_FD_TOL);
        }
        free(M);
        free(xy);
        free(vxy);
        free(xp);
        free(xm);
        sk_data_free(d);
        sk_model_free(m);
    }
}

/* Model checks name the parameter and link. */
static void test_model_checks(void **st)
{
    (void)st;
    char err[200];
    assert_null(sk_model_new(1));
    assert_null(sk_model_new(SK_MAX_LINKS + 1));
    sk_model *m = sk_model_new(6);
    m->mass[2] = -1.0;
    assert_int_equal(sk_model_finish(m, err, sizeof err), -1);
    assert_non_null(strstr(err, "mass of link 3"));
    m->mass[2] = 0.1;
    m->v_eps = 0.0;
    assert_int_equal(sk_model_finish(m, err, sizeof err), -1);
    assert_non_null(strstr(err, "v_eps"));
    assert_null(strstr(err, "of link")); /* a model-wide parameter names no link */
    m->v_eps = 1e-3;
    m->n = 7;
    assert_int_equal(sk_model_finish(m, err, sizeof err), -1);
    m->n = 6;
    assert_int_equal(sk_model_finish(m, err, sizeof err), 0);
    /* Derived rectangle inertia m (4 l^2 + 4 w^2) / 12. */
    assert_true(fabs(m->inertia[0] - 0.1 * (0.16 * 0.16 + 0.05 * 0.05) / 12.0) < 1e-18);
    sk_model_free(m);
}

/* sk_reset zeroes every state, input and output array over its whole length, the time,
 * the step count and the warning. */
static void test_reset(void **st)
{
    (void)st;
    for (int n = 2; n <= 9; n += 7) {
        sk_model *m = sk_model_new(n);
        sk_data *d = sk_data_new(m);
        for (int k = 0; k < n + 2; k++) d->q[k] = d->qd[k] = d->qdd[k] = 1.0 + k;
        for (int k = 0; k < n - 1; k++) d->tau[k] = 2.0;
        for (int k = 0; k < 3 * n; k++) d->fext[k] = d->ffric[k] = 3.0;
        d->t = 4.0;
        d->step = 5;
        d->warn.code = SK_WARN_RUNAWAY;
        d->warn.step = 7;
        d->warn.link = 2;
        sk_reset(m, d);
        for (int k = 0; k < n + 2; k++)
            assert_true(d->q[k] == 0.0 && d->qd[k] == 0.0 && d->qdd[k] == 0.0);
        for (int k = 0; k < n - 1; k++) assert_true(d->tau[k] == 0.0);
        for (int k = 0; k < 3 * n; k++) assert_true(d->fext[k] == 0.0 && d->ffric[k] == 0.0);
        assert_true(d->t == 0.0);
        assert_int_equal(d->step, 0);
        assert_int_equal(d->warn.code, SK_OK);
        assert_int_equal(d->warn.step, 0);
        assert_int_equal(d->warn.link, 0);
        sk_data_free(d);
        sk_model_free(m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_aba_n2),         cmocka_unit_test(test_aba_n3),
        cmocka_unit_test(test_aba_n6),         cmocka_unit_test(test_aba_n17),
        cmocka_unit_test(test_aba_n64),        cmocka_unit_test(test_friction_direction),
        cmocka_unit_test(test_friction_reference),
        cmocka_unit_test(test_reset),
        cmocka_unit_test(test_model_checks),   cmocka_unit_test(test_sincos),
        cmocka_unit_test(test_sincos_pair),
        cmocka_unit_test(test_diagnostics),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
