/* test_kernel_inverse.c: inverse dynamics (sk_rnea, sk_inverse), the mass matrix
 * (sk_mass_matrix) and the link-centre Jacobians (sk_link_jacobian(s)) against forward
 * dynamics, the independent O(N^3) Lagrangian reference (tests/ref/) and finite
 * differences, on random models and states.  The binary is linked with
 * --wrap=malloc/calloc/realloc/free (kernel/module.mk) to check that none allocates. */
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

#include "alloc_count.h"

/* Random states per link count. */
#define STATES 300
/* ID(FD(tau)) against tau, relative to |tau| + |base forces scale|: ABA and RNEA are
 * both backward stable, so the round trip loses a few cond(M) * 1e-16 (cond(M) below
 * ~1e6 for these chains, as in test_kernel_aba.c). */
#define ROUNDTRIP_REL_TOL 1e-9
/* M of the kernel against the reference's M, relative Frobenius norm: both are sums of
 * O(N) products of the same magnitudes, rounding ~N * 1e-16. */
#define MASS_REL_TOL 1e-12
/* Central differences of link centres with step FD_H: truncation error h^2/6 |d3c|
 * ~ 1e-11 * l (l < 0.3 m), rounding 1e-16 / h ~ 1e-11; 1e-8 leaves a wide margin. */
#define FD_H 1e-5
#define FD_ABS_TOL 1e-8
/* J qd against sk_link_pose's velocity (same sums, different order). */
#define VEL_ABS_TOL 1e-12

static sk_model *random_model(int n, uint64_t *rng, sk_friction fr)
{
    sk_model *m = kt_random_model(n, rng, 1, fr);
    assert_non_null(m);
    return m;
}

/* ID(q, qd, FD(q, qd, tau)) = tau with a zero base wrench, for each friction model
 * (sk_forward / sk_inverse) and for the bare passes (sk_aba / sk_rnea, gf compared with
 * the generalized forces of tau). */
static void check_roundtrip(int n, uint64_t seed, sk_friction fr)
{
    uint64_t rng = seed;
    sk_model *m = random_model(n, &rng, fr);
    sk_data *d = sk_data_new(m);
    assert_non_null(d);
    const int nq = n + 2;
    double *qdd = malloc((size_t)nq * sizeof(double));
    double *tau = malloc((size_t)(n - 1) * sizeof(double));
    double *gf = malloc((size_t)nq * sizeof(double));
    double *gtau = malloc((size_t)nq * sizeof(double));
    double worst = 0.0, worst_gf = 0.0;
    for (int s = 0; s < STATES; s++) {
        kt_random_state(m, d, &rng);
        sk_forward(m, d);
        memcpy(qdd, d->qdd, (size_t)nq * sizeof(double));
        double base[3];
        const long before = n_alloc;
        sk_inverse(m, d, qdd, tau, base);
        assert_int_equal(n_alloc, before);
        /* absolute: the torques are ~1 N m and the forces ~1 N */
        const double e = fmax(kt_diff2(tau, d->tau, n - 1), kt_norm2(base, 3));
        worst = fmax(worst, e);
        if (e > ROUNDTRIP_REL_TOL)
            fail_msg("N=%d friction %d state %d: ID(FD(tau)) - tau = %.3e > %.1e", n, (int)fr,
                     s, e, ROUNDTRIP_REL_TOL);

        /* Bare passes: sk_aba with wext = fext, sk_rnea gives the generalized forces of
         * tau: [0, 0, tau_1, tau_2 - tau_1, ..., -tau_{N-1}]. */
        sk_aba(m, d->ws, d->q, d->qd, d->tau, d->fext, qdd);
        sk_rnea(m, d->ws, d->q, d->qd, qdd, d->fext, gf);
        gtau[0] = gtau[1] = 0.0;
        for (int i = 0; i < n; i++)
            gtau[2 + i] = (i < n - 1 ? d->tau[i] : 0.0) - (i > 0 ? d->tau[i - 1] : 0.0);
        const double eg = kt_diff2(gf, gtau, nq);
        worst_gf = fmax(worst_gf, eg);
        if (eg > ROUNDTRIP_REL_TOL)
            fail_msg("N=%d state %d: RNEA(ABA(tau)) generalized forces off by %.3e", n, s, eg);
    }
    printf("# N=%d friction %d: %d states, max |ID(FD(tau)) - tau, base| %.2e, bare passes "
           "%.2e (tol %.0e)\n",
           n, (int)fr, STATES, worst, worst_gf, ROUNDTRIP_REL_TOL);
    free(qdd);
    free(tau);
    free(gf);
    free(gtau);
    sk_data_free(d);
    sk_model_free(m);
}

static void test_roundtrip_n2(void **st) { (void)st; check_roundtrip(2, 21, SK_FRICTION_COULOMB); }
static void test_roundtrip_n6(void **st) { (void)st; check_roundtrip(6, 22, SK_FRICTION_COULOMB); }
static void test_roundtrip_n6_viscous(void **st) { (void)st; check_roundtrip(6, 23, SK_FRICTION_VISCOUS); }
static void test_roundtrip_n6_none(void **st) { (void)st; check_roundtrip(6, 24, SK_FRICTION_NONE); }
static void test_roundtrip_n64(void **st) { (void)st; check_roundtrip(64, 25, SK_FRICTION_COULOMB); }

/* M of the kernel against ref_mass_matrix; its symmetry and the kinetic energy
 * qd^T M qd / 2 against sk_kinetic_energy. */
static void check_mass(int n, uint64_t seed)
{
    uint64_t rng = seed;
    sk_model *m = random_model(n, &rng, SK_FRICTION_COULOMB);
    sk_data *d = sk_data_new(m);
    const int nq = n + 2;
    double *M = malloc((size_t)nq * nq * sizeof(double));
    double *R = malloc((size_t)nq * nq * sizeof(double));
    double worst = 0.0, worst_ke = 0.0;
    for (int s = 0; s < STATES; s++) {
        kt_random_state(m, d, &rng);
        const long before = n_alloc;
        sk_mass_matrix(m, d->ws, d->q, M);
        assert_int_equal(n_alloc, before);
        ref_mass_matrix(n, m->mass, m->half_len, m->inertia, d->q, R);
        const double e = kt_diff2(M, R, nq * nq) / kt_norm2(R, nq * nq);
        worst = fmax(worst, e);
        if (e > MASS_REL_TOL)
            fail_msg("N=%d state %d: mass matrix relative error %.3e > %.1e", n, s, e,
                     MASS_REL_TOL);
        double ke = 0.0;
        for (int r = 0; r < nq; r++)
            for (int c = 0; c < nq; c++)
                ke += 0.5 * d->qd[r] * M[r * nq + c] * d->qd[c];
        const double ek = fabs(ke - sk_kinetic_energy(m, d)) / ke;
        worst_ke = fmax(worst_ke, ek);
        assert_true(ek <= MASS_REL_TOL);
    }
    printf("# N=%d: %d states, max relative error of M vs the Lagrangian reference %.2e, "
           "of qd'Mqd/2 vs kinetic energy %.2e (tol %.0e)\n",
           n, STATES, worst, worst_ke, MASS_REL_TOL);
    free(M);
    free(R);
    sk_data_free(d);
    sk_model_free(m);
}

static void test_mass_n2(void **st) { (void)st; check_mass(2, 31); }
static void test_mass_n6(void **st) { (void)st; check_mass(6, 32); }
static void test_mass_n33(void **st) { (void)st; check_mass(33, 33); }

/* Jacobians: columns against central differences of sk_link_centres (and of theta),
 * J qd against sk_link_pose's velocity, the stacked form against the per-link one, and
 * sum_i m_i Jv_i^T Jv_i + I_i Jw_i^T Jw_i against the reference's M. */
static void check_jacobians(int n, uint64_t seed)
{
    uint64_t rng = seed;
    sk_model *m = random_model(n, &rng, SK_FRICTION_COULOMB);
    sk_data *d = sk_data_new(m);
    const int nq = n + 2;
    double *J = malloc((size_t)3 * n * nq * sizeof(double));
    double *J1 = malloc((size_t)3 * nq * sizeof(double));
    double *xp = malloc((size_t)2 * n * sizeof(double));
    double *xm = malloc((size_t)2 * n * sizeof(double));
    double *R = malloc((size_t)nq * nq * sizeof(double));
    double *MJ = malloc((size_t)nq * nq * sizeof(double));
    double worst_fd = 0.0, worst_m = 0.0;
    for (int s = 0; s < STATES / 10; s++) {
        kt_random_state(m, d, &rng);
        const long before = n_alloc;
        sk_link_jacobians(m, d->q, J);
        assert_int_equal(n_alloc, before);
        for (int k = 0; k < nq; k++) {
            const double q0 = d->q[k];
            d->q[k] = q0 + FD_H;
            sk_link_centres(m, d, xp, NULL);
            d->q[k] = q0 - FD_H;
            sk_link_centres(m, d, xm, NULL);
            d->q[k] = q0;
            for (int i = 0; i < n; i++) {
                for (int a = 0; a < 2; a++) {
                    const double fd = (xp[2 * i + a] - xm[2 * i + a]) / (2.0 * FD_H);
                    const double e = fabs(fd - J[(size_t)(3 * i + a) * nq + k]);
                    worst_fd = fmax(worst_fd, e);
                    if (e > FD_ABS_TOL)
                        fail_msg("N=%d link %d coord %d: d%c/dq %.9f vs difference %.9f", n, i,
                                 k, a ? 'y' : 'x', J[(size_t)(3 * i + a) * nq + k], fd);
                }
                /* theta_i depends on q[2 + i] alone */
                assert_true(J[(size_t)(3 * i + 2) * nq + k] == (k == 2 + i ? 1.0 : 0.0));
            }
        }
        for (int i = 0; i < n; i++) {
            sk_link_jacobian(m, d->q, i, J1);
            assert_memory_equal(J1, J + (size_t)3 * i * nq, (size_t)3 * nq * sizeof(double));
            double pose[3], vel[3];
            sk_link_pose(m, d, i, pose, vel);
            for (int a = 0; a < 3; a++) {
                double v = 0.0;
                for (int k = 0; k < nq; k++)
                    v += J1[a * nq + k] * d->qd[k];
                assert_true(fabs(v - vel[a]) <= VEL_ABS_TOL);
            }
        }
        for (int r = 0; r < nq; r++)
            for (int c = 0; c < nq; c++) {
                double v = 0.0;
                for (int i = 0; i < n; i++) {
                    const double *Ji = J + (size_t)3 * i * nq;
                    v += m->mass[i] * (Ji[r] * Ji[c] + Ji[nq + r] * Ji[nq + c]) +
                         m->inertia[i] * Ji[2 * nq + r] * Ji[2 * nq + c];
                }
                MJ[r * nq + c] = v;
            }
        ref_mass_matrix(n, m->mass, m->half_len, m->inertia, d->q, R);
        const double em = kt_diff2(MJ, R, nq * nq) / kt_norm2(R, nq * nq);
        worst_m = fmax(worst_m, em);
        assert_true(em <= MASS_REL_TOL);
    }
    /* A bad link index writes nothing. */
    J1[0] = 42.0;
    sk_link_jacobian(m, d->q, n, J1);
    sk_link_jacobian(m, d->q, -1, J1);
    assert_true(J1[0] == 42.0);
    printf("# N=%d: Jacobians vs central differences max error %.2e (tol %.0e); J'diag(m,I)J "
           "vs reference M %.2e\n",
           n, worst_fd, FD_ABS_TOL, worst_m);
    free(J);
    free(J1);
    free(xp);
    free(xm);
    free(R);
    free(MJ);
    sk_data_free(d);
    sk_model_free(m);
}

static void test_jacobians_n2(void **st) { (void)st; check_jacobians(2, 41); }
static void test_jacobians_n7(void **st) { (void)st; check_jacobians(7, 42); }
static void test_jacobians_n20(void **st) { (void)st; check_jacobians(20, 43); }

/* Statics by hand: a chain at rest (qd = 0, qdd = 0) with one force on the head needs
 * the opposite force and moment at the tail tip, and the head joint carries the force's
 * moment about it. */
static void test_rnea_static_force(void **st)
{
    (void)st;
    sk_model *m = sk_model_new(6);
    sk_data *d = sk_data_new(m);
    double qdd[8] = {0}, gf[8], wext[18] = {0}, tau[5], base[3];
    wext[3 * 5 + 2] = 2.0; /* f_y = 2 N on the head's centre, straight chain along +x */
    sk_rnea(m, d->ws, d->q, NULL, qdd, wext, gf);
    sk_gf_to_torques(m, gf, tau, base);
    /* to hold the chain still the base supplies -2 N and the moment about the tail tip:
     * the head centre is at x = 11 l = 0.88 m */
    assert_true(fabs(base[1] + 2.0) < 1e-15 && fabs(base[0]) < 1e-15);
    assert_true(fabs(base[2] + 2.0 * 0.88) < 1e-14);
    /* the last joint (at x = 0.80 m) holds the head against the force's moment about it,
     * +2 N * 0.08 m: -tau_5 acts on the head, so tau_5 = +0.16 N m */
    assert_true(fabs(tau[4] - 0.16) < 1e-14);
    sk_data_free(d);
    sk_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_roundtrip_n2),   cmocka_unit_test(test_roundtrip_n6),
        cmocka_unit_test(test_roundtrip_n6_viscous), cmocka_unit_test(test_roundtrip_n6_none),
        cmocka_unit_test(test_roundtrip_n64),  cmocka_unit_test(test_mass_n2),
        cmocka_unit_test(test_mass_n6),        cmocka_unit_test(test_mass_n33),
        cmocka_unit_test(test_jacobians_n2),   cmocka_unit_test(test_jacobians_n7),
        cmocka_unit_test(test_jacobians_n20),  cmocka_unit_test(test_rnea_static_force),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
