/* test_kernel_motion.c: the kernel's integrated motion against physics: conservation
 * laws, Coulomb and viscous sliding, RK4 order, repeatability, trouble detection. */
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

/* Energy and angular momentum drift over 10 s at the default RK4 step (issue item 2). */
#define CONSERVE_REL_TOL 1e-6
#define CONSERVE_T 10.0
/* Linear and angular momentum under internal torques only (5 s, torques that make the
 * energy change several-fold): the dynamics conserve both exactly, but neither is linear
 * in (q, qd) (the coefficients depend on the angles), so RK4 keeps them to its O(h^4)
 * truncation error, the same bound as energy above. */
#define INTERNAL_REL_TOL 1e-6
/* Sliding stop distance v0^2 / (2 mu g) within 1 %; the regularised sign adds about
 * (v_eps/v0)^2 ln(2 v0/v_eps) ~ 3e-5 relative at v0 = 0.5 m/s, v_eps = 1 mm/s. */
#define STOP_REL_TOL 0.01
#define STOP_V0 0.5
/* Observed order log2(e(h)/e(h/2)) of RK4 within 0.2 of 4 for h = 1.25 ms .. 0.156 ms
 * (asymptotic there: 3.91, 3.96, 3.98; above 2 ms the error is pre-asymptotic, 3.5),
 * and of semi-implicit Euler within 0.2 of 1. */
#define RK4_ORDER_TOL 0.2
#define EULER_ORDER_TOL 0.2

/* Serpentine locomotion needs anisotropic friction (paper section II): under the paper's
 * gait (PD eq. 9 tracking eq. 7, 1 ms control period) for 5 s, the centre of mass of the
 * paper's robot moves forward (toward the head, +x) with mu_n > mu_t, stays within a few
 * cm with equal coefficients and goes backward with mu_t > mu_n.  Each advance is checked
 * on both sides against its measured value (RK4 at the default step: 0.157, -0.029 and
 * -0.072 m): within 15 % (a different integrator or step moves it by far less, see
 * docs/kernel-step.md; a wrong friction term by far more), the equal case within
 * +-0.02 m of its small measured drift. */
#define GAIT_FORWARD 0.157      /* m in 5 s with mu_t = 0.05, mu_n = 0.5 */
#define GAIT_ISOTROPIC -0.029   /* m in 5 s with mu_t = mu_n = 0.5       */
#define GAIT_REVERSE -0.072     /* m in 5 s with mu_t = 0.5, mu_n = 0.05 */
#define GAIT_REL_TOL 0.15
#define GAIT_ISO_ABS_TOL 0.02

static void shaped_state(const sk_model *m, sk_data *d, uint64_t seed)
{
    uint64_t rng = seed;
    d->q[0] = 0.2;
    d->q[1] = -0.1;
    d->qd[0] = 0.05;
    d->qd[1] = -0.03;
    for (int i = 0; i < m->n; i++) {
        d->q[2 + i] = 0.4 * sin(1.3 * i) + kt_uniform(&rng, -0.1, 0.1);
        d->qd[2 + i] = 1.0 + kt_uniform(&rng, -1.0, 1.0);
    }
}

static void test_energy_angular_momentum(void **st)
{
    (void)st;
    sk_model *m = sk_model_new(6);
    m->friction = SK_FRICTION_NONE;
    sk_data *d = sk_data_new(m);
    shaped_state(m, d, 7);
    const double h = sk_default_dt(SK_RK4);
    const double e0 = sk_kinetic_energy(m, d);
    double l0, p0[2];
    sk_momentum(m, d, p0, &l0);
    double de = 0.0, dl = 0.0;
    const long steps = lround(CONSERVE_T / h);
    for (long k = 0; k < steps; k++) {
        assert_int_equal(sk_step(m, d, h, SK_RK4), SK_OK);
        double l, p[2];
        sk_momentum(m, d, p, &l);
        de = fmax(de, fabs(sk_kinetic_energy(m, d) - e0) / e0);
        dl = fmax(dl, fabs(l - l0) / fabs(l0));
    }
    printf("# RK4 h=%g s, %g s: max energy drift %.2e, angular momentum drift %.2e (tol %.0e)\n",
           h, CONSERVE_T, de, dl, CONSERVE_REL_TOL);
    assert_true(de <= CONSERVE_REL_TOL);
    assert_true(dl <= CONSERVE_REL_TOL);
    sk_data_free(d);
    sk_model_free(m);
}

static void test_internal_torques(void **st)
{
    (void)st;
    sk_model *m = sk_model_new(6);
    m->friction = SK_FRICTION_NONE;
    sk_data *d = sk_data_new(m);
    shaped_state(m, d, 9);
    uint64_t rng = 99;
    const double h = sk_default_dt(SK_RK4);
    double p0[2], l0;
    sk_momentum(m, d, p0, &l0);
    const double pn0 = hypot(p0[0], p0[1]);
    double dp = 0.0, dl = 0.0, e_change = 0.0;
    const double e0 = sk_kinetic_energy(m, d);
    for (long k = 0; k < 20000; k++) {
        if (k % 8 == 0) /* new random torques every 2 ms, held in between */
            for (int j = 0; j < m->n - 1; j++)
                d->tau[j] = kt_uniform(&rng, -0.2, 0.2);
        assert_int_equal(sk_step(m, d, h, SK_RK4), SK_OK);
        double p[2], l;
        sk_momentum(m, d, p, &l);
        dp = fmax(dp, hypot(p[0] - p0[0], p[1] - p0[1]) / pn0);
        dl = fmax(dl, fabs(l - l0) / fabs(l0));
    }
    e_change = fabs(sk_kinetic_energy(m, d) - e0) / e0;
    printf("# internal torques, 5 s: linear momentum drift %.2e, angular %.2e (tol %.0e); "
           "energy changed by %.2f (torques do work)\n",
           dp, dl, INTERNAL_REL_TOL, e_change);
    assert_true(dp <= INTERNAL_REL_TOL);
    assert_true(dl <= INTERNAL_REL_TOL);
    assert_true(e_change > 1e-3); /* the torques did act */
    sk_data_free(d);
    sk_model_free(m);
}

/* A straight chain (one rigid rod while it slides without turning) launched at v0
 * along or across its axis; returns the distance slid. */
static double slide(sk_friction fr, int across, sk_integrator integ)
{
    sk_model *m = sk_model_new(2);
    m->friction = fr;
    sk_data *d = sk_data_new(m);
    d->qd[across ? 1 : 0] = STOP_V0;
    const double h = sk_default_dt(integ);
    const double mu = across ? m->mu_n[0] : m->mu_t[0];
    const double tstop = fr == SK_FRICTION_COULOMB
                             ? STOP_V0 / (mu * m->gravity)
                             : m->mass[0] / (across ? m->c_n[0] : m->c_t[0]);
    const long steps = lround(4.0 * tstop / h); /* Coulomb stops at tstop; viscous e^-4 */
    for (long k = 0; k < steps; k++)
        assert_int_equal(sk_step(m, d, h, integ), SK_OK);
    /* It slid straight: no turning, no sideways drift. */
    assert_true(fabs(d->q[2]) < 1e-12 && fabs(d->q[3]) < 1e-12);
    const double dist = across ? d->q[1] : d->q[0];
    assert_true(fabs(across ? d->q[0] : d->q[1]) < 1e-12);
    sk_data_free(d);
    sk_model_free(m);
    return dist;
}

static void test_coulomb_stop(void **st)
{
    (void)st;
    sk_model *m = sk_model_new(2);
    const double g = m->gravity, mut = m->mu_t[0], mun = m->mu_n[0];
    sk_model_free(m);
    for (int integ = 0; integ < 2; integ++) {
        const double along = slide(SK_FRICTION_COULOMB, 0, (sk_integrator)integ);
        const double across = slide(SK_FRICTION_COULOMB, 1, (sk_integrator)integ);
        const double ea = STOP_V0 * STOP_V0 / (2.0 * mut * g);
        const double en = STOP_V0 * STOP_V0 / (2.0 * mun * g);
        printf("# Coulomb %s: along %.6f m (expected %.6f, %+.2e), across %.6f m (expected "
               "%.6f, %+.2e)\n",
               integ == SK_RK4 ? "rk4" : "euler", along, ea, along / ea - 1.0, across, en,
               across / en - 1.0);
        assert_true(fabs(along / ea - 1.0) <= STOP_REL_TOL);
        assert_true(fabs(across / en - 1.0) <= STOP_REL_TOL);
    }
}

/* Viscous: v' = -(c/m) v, so the distance after 4 time constants is v0 m/c (1 - e^-4). */
static void test_viscous_slide(void **st)
{
    (void)st;
    sk_model *m = sk_model_new(2);
    const double ea = STOP_V0 * m->mass[0] / m->c_t[0] * (1.0 - exp(-4.0));
    const double en = STOP_V0 * m->mass[0] / m->c_n[0] * (1.0 - exp(-4.0));
    sk_model_free(m);
    const double along = slide(SK_FRICTION_VISCOUS, 0, SK_RK4);
    const double across = slide(SK_FRICTION_VISCOUS, 1, SK_RK4);
    printf("# viscous: along %.6f (expected %.6f), across %.6f (expected %.6f)\n", along, ea,
           across, en);
    assert_true(fabs(along / ea - 1.0) <= STOP_REL_TOL);
    assert_true(fabs(across / en - 1.0) <= STOP_REL_TOL);
}

/* Final state after T with step h from the shaped state, constant torques, no friction. */
static void run_smooth(int nsteps, double T, sk_integrator integ, double *out)
{
    sk_model *m = sk_model_new(6);
    m->friction = SK_FRICTION_NONE;
    sk_data *d = sk_data_new(m);
    shaped_state(m, d, 3);
    for (int j = 0; j < m->n - 1; j++)
        d->tau[j] = 0.02 * (j - 2);
    const double h = T / nsteps;
    for (int k = 0; k < nsteps; k++)
        sk_step(m, d, h, integ);
    memcpy(out, d->q, 8 * sizeof(double));
    memcpy(out + 8, d->qd, 8 * sizeof(double));
    sk_data_free(d);
    sk_model_free(m);
}

static void check_order(sk_integrator integ, int n0, int nref, double expect, double tol)
{
    const double T = 0.5;
    double ref[16], y[16];
    run_smooth(nref, T, SK_RK4, ref); /* reference: RK4 at a much finer step */
    double prev = 0.0;
    for (int r = 0; r < 4; r++) {
        const int ns = n0 << r;
        run_smooth(ns, T, integ, y);
        double e = 0.0;
        for (int k = 0; k < 16; k++)
            e = fmax(e, fabs(y[k] - ref[k]));
        if (r > 0) {
            const double order = log2(prev / e);
            printf("# %s h=%.3g ms: error %.3e, observed order %.3f\n",
                   integ == SK_RK4 ? "rk4" : "euler", 1e3 * T / ns, e, order);
            assert_true(fabs(order - expect) <= tol);
        } else {
            printf("# %s h=%.3g ms: error %.3e\n", integ == SK_RK4 ? "rk4" : "euler",
                   1e3 * T / ns, e);
        }
        prev = e;
    }
}

static void test_rk4_order(void **st)
{
    (void)st;
    check_order(SK_RK4, 400, 12800, 4.0, RK4_ORDER_TOL);
}

static void test_euler_order(void **st)
{
    (void)st;
    check_order(SK_EULER, 400, 12800, 1.0, EULER_ORDER_TOL);
}

/* Same inputs, bit-identical trajectories: two fresh data objects, Coulomb friction,
 * time-varying torques, every integrator. */
static void test_repeatable(void **st)
{
    (void)st;
    for (int integ = 0; integ < 4; integ++) {
        double *traj[2];
        sk_model *m = sk_model_new(6);
        for (int r = 0; r < 2; r++) {
            sk_data *d = sk_data_new(m);
            traj[r] = malloc(sizeof(double) * 16 * 2000);
            const double h = sk_default_dt((sk_integrator)integ);
            for (int k = 0; k < 2000; k++) {
                for (int j = 0; j < 5; j++)
                    d->tau[j] = 0.05 * sin(6.283185307179586 * d->t + 1.2566 * j);
                sk_step(m, d, h, (sk_integrator)integ);
                memcpy(traj[r] + 16 * k, d->q, 8 * sizeof(double));
                memcpy(traj[r] + 16 * k + 8, d->qd, 8 * sizeof(double));
            }
            sk_data_free(d);
        }
        assert_memory_equal(traj[0], traj[1], sizeof(double) * 16 * 2000);
        /* and it moved */
        assert_true(fabs(traj[0][16 * 1999 + 2]) > 1e-6);
        free(traj[0]);
        free(traj[1]);
        sk_model_free(m);
    }
}

static void test_trouble_detected(void **st)
{
    (void)st;
    char buf[128];
    sk_model *m = sk_model_new(6);
    sk_data *d = sk_data_new(m);
    const double h = sk_default_dt(SK_RK4);
    for (int k = 0; k < 10; k++)
        assert_int_equal(sk_step(m, d, h, SK_RK4), SK_OK);
    d->qd[2 + 4] = 2.0 * m->runaway_speed; /* link 5 spins away */
    assert_int_equal(sk_step(m, d, h, SK_EULER), SK_WARN_RUNAWAY);
    assert_int_equal(d->warn.step, 11);
    assert_int_equal(d->warn.link, 5);
    assert_string_equal(sk_warning_str(&d->warn, buf, sizeof buf),
                        "runaway speed at step 11, link 5");
    /* The limit is the model's: sk_reset keeps a lowered one, and it applies. */
    m->runaway_speed = 5.0;
    assert_int_equal(sk_model_finish(m, buf, sizeof buf), 0);
    sk_reset(m, d);
    d->qd[0] = 6.0;
    assert_int_equal(sk_step(m, d, h, SK_RK4), SK_WARN_RUNAWAY);
    assert_int_equal(d->warn.link, 0);
    m->runaway_speed = 0.0;
    assert_int_equal(sk_model_finish(m, buf, sizeof buf), -1);
    assert_non_null(strstr(buf, "runaway_speed"));
    m->runaway_speed = 1e3;
    assert_int_equal(sk_model_finish(m, buf, sizeof buf), 0);
    sk_reset(m, d);
    d->tau[2] = NAN;
    assert_int_equal(sk_step(m, d, h, SK_RK4), SK_WARN_NONFINITE);
    assert_int_equal(d->warn.step, 1);
    assert_non_null(strstr(sk_warning_str(&d->warn, buf, sizeof buf), "non-finite state at step 1"));
    /* A NaN in one link's angle is reported at that link when nothing else is bad yet:
     * only q changes, then the check runs on the state. */
    sk_reset(m, d);
    d->q[2 + 2] = INFINITY;
    sk_step(m, d, h, SK_EULER);
    assert_int_equal(d->warn.code, SK_WARN_NONFINITE);
    sk_data_free(d);
    sk_model_free(m);
}

/* The diagnostics keep the angles' cos and sin between calls: after any change of q
 * (here one angle by 1e-6 rad, then a reset) they agree bit for bit with a fresh data
 * object holding the same state. */
static void test_diag_after_change(void **st)
{
    (void)st;
    sk_model *m = sk_model_new(6);
    sk_data *d = sk_data_new(m), *f = sk_data_new(m);
    shaped_state(m, d, 9);
    double a[12], b[12], p[3], pf[3];
    sk_link_centres(m, d, a, NULL);
    d->q[2 + 3] += 1e-6;
    sk_link_centres(m, d, a, NULL);
    memcpy(f->q, d->q, 8 * sizeof(double));
    memcpy(f->qd, d->qd, 8 * sizeof(double));
    sk_link_centres(m, f, b, NULL);
    assert_memory_equal(a, b, sizeof a);
    sk_link_pose(m, d, 5, p, NULL);
    sk_link_pose(m, f, 5, pf, NULL);
    assert_memory_equal(p, pf, sizeof p);
    sk_reset(m, d);
    sk_reset(m, f);
    sk_link_centres(m, d, a, NULL);
    sk_link_centres(m, f, b, NULL);
    assert_memory_equal(a, b, sizeof a);
    assert_true(a[2] > 0.1); /* straight along +x: the second centre at 3 l */
    sk_data_free(d);
    sk_data_free(f);
    sk_model_free(m);
}

static double gait_advance(double mu_t, double mu_n)
{
    sk_model *m = sk_model_new(6);
    for (int i = 0; i < 6; i++) {
        m->mu_t[i] = mu_t;
        m->mu_n[i] = mu_n;
    }
    assert_int_equal(sk_model_finish(m, NULL, 0), 0);
    sk_data *d = sk_data_new(m);
    double c0[2], c1[2];
    sk_com(m, d, c0, NULL);
    const double h = sk_default_dt(SK_RK4), pi = 3.14159265358979323846;
    for (int k = 0; k < 5000; k++) { /* 1 ms control period, 4 plant steps each */
        for (int i = 0; i < 5; i++) {
            const double a = 2.0 * pi * d->t + i * 2.0 * pi / 5.0;
            const double phi = d->q[2 + i] - d->q[3 + i], phid = d->qd[2 + i] - d->qd[3 + i];
            d->tau[i] = 1.25 * (pi / 12.0 * sin(a) - phi) + 0.1 * (pi / 6.0 * pi * cos(a) - phid);
        }
        for (int s = 0; s < 4; s++)
            assert_int_equal(sk_step(m, d, h, SK_RK4), SK_OK);
    }
    sk_com(m, d, c1, NULL);
    sk_data_free(d);
    sk_model_free(m);
    return c1[0] - c0[0];
}

static void test_anisotropy_propels(void **st)
{
    (void)st;
    const double fwd = gait_advance(0.05, 0.5), iso = gait_advance(0.5, 0.5),
                 rev = gait_advance(0.5, 0.05);
    printf("# gait, 5 s: CoM advance %.3f m (mu_n > mu_t), %.3f m (equal), %.3f m (mu_t > mu_n)\n",
           fwd, iso, rev);
    assert_true(fabs(fwd / GAIT_FORWARD - 1.0) <= GAIT_REL_TOL);
    assert_true(fabs(iso - GAIT_ISOTROPIC) <= GAIT_ISO_ABS_TOL);
    assert_true(fabs(rev / GAIT_REVERSE - 1.0) <= GAIT_REL_TOL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_energy_angular_momentum),
        cmocka_unit_test(test_internal_torques),
        cmocka_unit_test(test_coulomb_stop),
        cmocka_unit_test(test_viscous_slide),
        cmocka_unit_test(test_rk4_order),
        cmocka_unit_test(test_euler_order),
        cmocka_unit_test(test_repeatable),
        cmocka_unit_test(test_trouble_detected),
        cmocka_unit_test(test_anisotropy_propels),
        cmocka_unit_test(test_diag_after_change),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
