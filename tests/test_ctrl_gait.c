/* test_ctrl_gait.c: serpentine gait generator (eq. 7 with an integrated phase). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <float.h>
#include <stdlib.h>
#include <math.h>

#include "snakectl/sc_gait.h"

#define PI_D 3.14159265358979323846
#define NJ 5                         /* the paper's robot: 6 links, 5 joints */
#define ALPHA (PI_D / 12.0)
#define BETA (2.0 * PI_D / 5.0)
#define DT 0.002
/* eq. 7 values at a given phase: one sincos (3 ulp) and one angle-addition step per
 * joint (about 2 ulp each), times alpha, plus the bias: 32 ulp of 1 is ample. */
#define EQ7_TOL (32.0 * FLT_EPSILON)
/* phase after K steps: each float addition rounds by at most half an ulp of 2 pi
 * (2.4e-7 rad), the omega*dt product by half an ulp of itself. */
#define PHASE_ULP (0.5 * 2.0 * PI_D * FLT_EPSILON)

static void init_paper(sc_gait *g)
{
    sc_gait_init(g, NJ, (float)ALPHA, (float)BETA, (float)(PI_D / 6.0), (float)(PI_D / 2.0));
}

static void test_eq7_values(void **state)
{
    (void)state;
    sc_gait g;
    init_paper(&g);
    const float psis[] = {0.0f, 0.3f, 1.7f, 3.1f, 4.9f, 6.2f};
    const float gammas[] = {0.0f, 0.1f, -0.2f};
    const float omega = 7.5f;
    for (size_t a = 0; a < sizeof psis / sizeof psis[0]; a++)
        for (size_t b = 0; b < sizeof gammas / sizeof gammas[0]; b++) {
            float p[NJ], r[NJ];
            g.psi = psis[a];
            assert_false(sc_gait_step(&g, omega, gammas[b], 1.0f, 0.0f, (float)DT, p, r));
            for (int i = 0; i < NJ; i++) {
                const double arg = (double)psis[a] + i * BETA;
                const double ref = ALPHA * sin(arg) + (double)gammas[b];
                const double rref = ALPHA * (double)omega * cos(arg);
                assert_true(fabs((double)p[i] - ref) <= EQ7_TOL);
                assert_true(fabs((double)r[i] - rref) <= EQ7_TOL * (double)omega);
            }
        }
}

static void test_phase_integration(void **state)
{
    (void)state;
    sc_gait g;
    init_paper(&g);
    float p[NJ], r[NJ];
    const float omega = (float)(2.0 * PI_D);
    const int K = 10000; /* 20 s, 20 turns of the phase */
    double ref = 0.0;
    for (int k = 0; k < K; k++) {
        sc_gait_step(&g, omega, 0.0f, 1.0f, 0.0f, (float)DT, p, r);
        ref += (double)(omega * (float)DT);
        assert_true(g.psi >= 0.0f && g.psi < (float)(2.0 * PI_D));
    }
    double d = fmod(ref, 2.0 * PI_D) - (double)g.psi;
    if (d > PI_D) d -= 2.0 * PI_D;
    if (d < -PI_D) d += 2.0 * PI_D;
    assert_true(fabs(d) <= K * PHASE_ULP);
}

/* The reason for integrating the phase: with omega_c stepping between its limits
 * the reference moves by at most alpha |omega| dt per period (mean value theorem),
 * while alpha sin(omega t) would jump when omega changes at a large t. */
static void test_continuity_under_omega_steps(void **state)
{
    (void)state;
    sc_gait g;
    init_paper(&g);
    float p[NJ], r[NJ], prev[NJ] = {0}; /* read from the second period on */
    const float omegas[] = {(float)(2.0 * PI_D), (float)(6.0 * PI_D), 0.0f, 3.3f, (float)(6.0 * PI_D)};
    double worst_ratio = 0.0;
    float omega_prev = omegas[0];
    for (int k = 0; k < 5000; k++) {
        const float omega = omegas[(k / 37) % 5]; /* a step every 37 periods */
        sc_gait_step(&g, omega, 0.05f, 1.0f, 0.0f, (float)DT, p, r);
        if (k > 0)
            for (int i = 0; i < NJ; i++) {
                const double bound = ALPHA * (double)omega_prev * DT + EQ7_TOL;
                const double ratio = fabs((double)p[i] - (double)prev[i]) / bound;
                if (ratio > worst_ratio) worst_ratio = ratio;
            }
        for (int i = 0; i < NJ; i++) prev[i] = p[i];
        omega_prev = omega;
    }
    assert_true(worst_ratio <= 1.0);
    /* Contrast: alpha sin(omega t) at the first switch (t = 37 dt, 2 pi -> 6 pi). */
    const double t = 37 * DT;
    const double jump = fabs(ALPHA * (sin(6.0 * PI_D * t) - sin(2.0 * PI_D * t)));
    assert_true(jump > 10.0 * ALPHA * 6.0 * PI_D * DT);
}

static void test_wave_travels_head_to_tail(void **state)
{
    (void)state;
    /* Joint i+1 (towards the head) reaches its maximum beta/omega before joint i. */
    sc_gait g;
    init_paper(&g);
    float p[NJ], r[NJ];
    const float omega = (float)(2.0 * PI_D);
    int t_peak[NJ];
    float best[NJ];
    for (int i = 0; i < NJ; i++) { t_peak[i] = -1; best[i] = -1.0f; }
    for (int k = 0; k < 500; k++) { /* exactly one gait cycle */
        sc_gait_step(&g, omega, 0.0f, 1.0f, 0.0f, (float)DT, p, r);
        for (int i = 0; i < NJ; i++)
            if (p[i] > best[i]) { best[i] = p[i]; t_peak[i] = k; }
    }
    const int lag = (int)lround(BETA / (double)omega / DT); /* 100 periods */
    for (int i = 0; i + 1 < NJ; i++) {
        int d = (t_peak[i] - t_peak[i + 1] + 500) % 500;
        assert_true(abs(d - lag) <= 1); /* peaks sampled at dt: one period of slack */
    }
}

static void test_limits(void **state)
{
    (void)state;
    sc_gait g;
    sc_gait_init(&g, NJ, (float)ALPHA, (float)BETA, 0.2f, 0.4f);
    float p[NJ], r[NJ];
    /* gamma beyond gamma_max is clipped */
    g.psi = 0.0f;
    assert_true(sc_gait_step(&g, 0.0f, 1.0f, 1.0f, 0.0f, (float)DT, p, r));
    assert_true(fabs((double)p[0] - 0.2) <= EQ7_TOL); /* sin(0) = 0: bias only */
    assert_true(sc_gait_step(&g, 0.0f, -1.0f, 1.0f, 0.0f, (float)DT, p, r));
    assert_true(fabs((double)p[0] + 0.2) <= EQ7_TOL);
    /* |phi_d| <= phi_max: alpha + gamma_max = 0.46 > 0.4 at the crest, rate 0 there */
    int clipped = 0;
    for (int k = 0; k < 500; k++) {
        bool lim = sc_gait_step(&g, (float)(2.0 * PI_D), 0.2f, 1.0f, 0.0f, (float)DT, p, r);
        for (int i = 0; i < NJ; i++) {
            assert_true(fabsf(p[i]) <= 0.4f);
            if (p[i] == 0.4f) { clipped++; assert_true(r[i] == 0.0f); assert_true(lim); }
        }
    }
    assert_true(clipped > 0);
    /* amplitude scale outside [0, 1] is clipped */
    g.psi = 1.0f;
    sc_gait_step(&g, 0.0f, 0.0f, 5.0f, 0.0f, (float)DT, p, r);
    assert_true(fabs((double)p[0] - ALPHA * sin(1.0)) <= EQ7_TOL);
    g.psi = 1.0f;
    sc_gait_step(&g, 0.0f, 0.1f, -1.0f, 0.0f, (float)DT, p, r);
    for (int i = 0; i < NJ; i++) assert_true(p[i] == 0.0f);
}

static void test_scale_and_rate(void **state)
{
    (void)state;
    sc_gait g;
    init_paper(&g);
    float p[NJ], r[NJ];
    const float s = 0.25f, s_rate = -2.0f, gamma = 0.1f, omega = 5.0f;
    g.psi = 0.8f;
    sc_gait_step(&g, omega, gamma, s, s_rate, (float)DT, p, r);
    for (int i = 0; i < NJ; i++) {
        const double arg = 0.8 + i * BETA;
        const double ref = s * (ALPHA * sin(arg) + gamma);
        const double rref = s * ALPHA * omega * cos(arg) + s_rate * (ALPHA * sin(arg) + gamma);
        assert_true(fabs((double)p[i] - ref) <= EQ7_TOL);
        assert_true(fabs((double)r[i] - rref) <= EQ7_TOL * 8.0); /* |omega|+|s_rate| < 8 */
    }
    /* the phase stands still at omega = 0 and reset puts it back to 0 */
    const float psi = g.psi;
    sc_gait_step(&g, 0.0f, gamma, s, 0.0f, (float)DT, p, r);
    assert_true(g.psi == psi);
    sc_gait_reset(&g);
    assert_true(g.psi == 0.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eq7_values),
        cmocka_unit_test(test_phase_integration),
        cmocka_unit_test(test_continuity_under_omega_steps),
        cmocka_unit_test(test_wave_travels_head_to_tail),
        cmocka_unit_test(test_limits),
        cmocka_unit_test(test_scale_and_rate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
