/* test_ctrl_controller.c: the whole controller: sc_init's checks, and sc_step's
 * input handling, modes, safe stop and the heading sign (controller.h). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <string.h>

#include "snakectl/controller.h"

#define PI_D 3.14159265358979323846
#define N 6
#define NJ (N - 1)
#define ALLJ 0x1fu
#define ALLIN (SC_IN_IMU | SC_IN_VEL | SC_IN_CMD)
/* float values of O(1) through a few operations: a handful of ulp */
#define STEP_TOL (16.0 * FLT_EPSILON)

static void test_default_is_the_paper(void **state)
{
    (void)state;
    sc_config c;
    sc_config_default(&c, N);
    assert_true(c.n_links == N);
    assert_true(fabs((double)c.alpha - PI_D / 12.0) <= 1e-7);
    assert_true(fabs((double)c.omega0 - 2.0 * PI_D) <= 1e-6);
    assert_true(fabs((double)c.beta - 2.0 * PI_D / 5.0) <= 1e-6);
    assert_true(c.k_omega == 6.0f && c.k_gamma == 0.05f && c.kp == 1.25f && c.kd == 0.1f);
    assert_true(c.period == 0.002f);
    assert_true(c.heading_law == SC_LAW_P && c.speed_law == SC_LAW_P);
    sc_ctrl s;
    assert_int_equal(sc_init(&s, &c), SC_OK);
}

/* Every field that sc_init checks, each made bad in turn. */
typedef struct { const char *name; size_t off; float bad; } bad_float;
#define BF(field, v) {#field, offsetof(sc_config, field), v}

static void test_init_refuses_each_bad_parameter(void **state)
{
    (void)state;
    const bad_float cases[] = {
        BF(period, 0.0f), BF(period, -0.002f), BF(period, NAN), BF(period, INFINITY),
        BF(alpha, -0.1f), BF(alpha, NAN), BF(alpha, 2.0f) /* > phi_max */,
        BF(beta, -0.5f), BF(beta, NAN), BF(beta, 7.0f),
        BF(omega0, 0.0f), BF(omega0, -1.0f), BF(omega0, NAN), BF(omega0, 100.0f) /* > max */,
        BF(omega_min, -1.0f), BF(omega_min, NAN), BF(omega_min, 7.0f) /* > omega0 */,
        BF(omega_max, 1.0f) /* < omega0 */, BF(omega_max, NAN), BF(omega_max, INFINITY),
        BF(gamma_max, -0.1f), BF(gamma_max, NAN), BF(gamma_max, 2.0f),
        BF(kp, -1.0f), BF(kp, NAN), BF(kd, -0.1f), BF(kd, INFINITY),
        BF(tau_max, 0.0f), BF(tau_max, -1.0f), BF(tau_max, NAN),
        BF(k_gamma, -0.05f), BF(k_gamma, NAN), BF(k_omega, -6.0f), BF(k_omega, NAN),
        BF(ki_gamma, -1.0f), BF(ki_gamma, NAN), BF(ki_omega, -1.0f), BF(ki_omega, INFINITY),
        BF(vel_filter_tc, -0.1f), BF(vel_filter_tc, NAN),
        BF(heading_filter_tc, -0.1f), BF(heading_filter_tc, NAN),
        BF(sensor_timeout, 0.0f), BF(sensor_timeout, 0.001f) /* < period */,
        BF(sensor_timeout, NAN), BF(sensor_timeout, 5000.0f) /* > 1000 s */,
        BF(cmd_timeout, -1.0f), BF(cmd_timeout, NAN), BF(cmd_timeout, INFINITY),
        BF(speed_cmd_max, -0.1f), BF(speed_cmd_max, NAN),
        BF(phi_max, 0.0f), BF(phi_max, 4.0f), BF(phi_max, NAN),
        BF(start_ramp, -1.0f), BF(start_ramp, NAN), BF(stop_ramp, -1.0f), BF(stop_ramp, NAN),
    };
    sc_config good;
    sc_config_default(&good, N);
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        sc_config c = good;
        memcpy((char *)&c + cases[k].off, &cases[k].bad, sizeof(float));
        sc_ctrl s;
        memset(&s, 0xa5, sizeof s);
        sc_ctrl before = s;
        const sc_status st = sc_init(&s, &c);
        if (st != SC_ERR_RANGE) fail_msg("%s = %g accepted (status %d)", cases[k].name, (double)cases[k].bad, st);
        /* nothing changed on error */
        assert_memory_equal(&s, &before, sizeof s);
    }
    /* the integer and enum fields */
    sc_ctrl s;
    sc_config c = good;
    c.n_links = 1;
    assert_int_equal(sc_init(&s, &c), SC_ERR_LINKS);
    c.n_links = SC_MAX_LINKS + 1;
    assert_int_equal(sc_init(&s, &c), SC_ERR_LINKS);
    c = good; c.imu_link = 0;
    assert_int_equal(sc_init(&s, &c), SC_ERR_RANGE);
    c = good; c.imu_link = N + 1;
    assert_int_equal(sc_init(&s, &c), SC_ERR_RANGE);
    c = good; c.heading_law = (sc_law)7;
    assert_int_equal(sc_init(&s, &c), SC_ERR_RANGE);
    c = good; c.speed_law = (sc_law)-1;
    assert_int_equal(sc_init(&s, &c), SC_ERR_RANGE);
    assert_int_equal(sc_init(NULL, &good), SC_ERR_ARG);
    assert_int_equal(sc_init(&s, NULL), SC_ERR_ARG);
    /* the largest robot the build allows is accepted */
    c = good; c.n_links = SC_MAX_LINKS; c.imu_link = 1;
    assert_int_equal(sc_init(&s, &c), SC_OK);
}

/* A straight robot at rest pointing along +x with every input fresh. */
static void base_input(sc_input *in, uint32_t t_us)
{
    memset(in, 0, sizeof *in);
    in->t_us = t_us;
    in->joints_fresh = ALLJ;
    in->fresh = ALLIN;
    in->speed_cmd = 0.17f;
}

static void make(sc_ctrl *s, sc_config *c)
{
    sc_config_default(c, N);
    assert_int_equal(sc_init(s, c), SC_OK);
}

static void test_idle_outputs_nothing(void **state)
{
    (void)state;
    sc_ctrl s;
    sc_config c;
    make(&s, &c);
    sc_input in;
    sc_output out;
    base_input(&in, 0u);
    in.phi[0] = 0.3f; /* a joint off straight: no torque while idle */
    sc_step(&s, &in, &out);
    assert_int_equal(out.mode, SC_MODE_IDLE);
    for (int j = 0; j < NJ; j++) assert_true(out.tau[j] == 0.0f && out.phi_ref[j] == 0.0f);
    assert_true(out.faults == 0u);
    /* the estimates run in idle too: heading = mean of the link angles */
    /* head IMU at yaw 0: theta_1 = 0.3 (tail), the others 0 */
    assert_true(fabs((double)out.heading - 0.3 / 6.0) <= STEP_TOL);
}

static void test_running_follows_eq7_and_eq9(void **state)
{
    (void)state;
    sc_ctrl s;
    sc_config c;
    make(&s, &c);
    sc_input in;
    sc_output out;
    base_input(&in, 0u);
    in.start = true;
    sc_step(&s, &in, &out);
    assert_int_equal(out.mode, SC_MODE_RUNNING);
    /* at rest with v_d = 0.17: omega_c = omega0 (1 + 6 * 0.17), gamma_c = 0 */
    assert_true(fabs((double)out.omega_c - 2.0 * PI_D * (1.0 + 6.0 * 0.17)) <= 1e-5);
    assert_true(out.gamma_c == 0.0f);
    /* first period: psi = 0: phi_d,i = alpha sin((i-1) beta); tau = kp phi_d + kd phi_d' */
    for (int j = 0; j < NJ; j++) {
        const double pd = PI_D / 12.0 * sin(j * 2.0 * PI_D / 5.0);
        const double rd = PI_D / 12.0 * (double)out.omega_c * cos(j * 2.0 * PI_D / 5.0);
        assert_true(fabs((double)out.phi_ref[j] - pd) <= STEP_TOL);
        assert_true(fabs((double)out.phi_rate_ref[j] - rd) <= STEP_TOL * 16.0);
        assert_true(fabs((double)out.tau[j] - (1.25 * pd + 0.1 * rd)) <= STEP_TOL * 4.0);
    }
    assert_true(out.gait_scale == 1.0f);
}

/* Sign convention, end to end: target 30 deg to the left of the heading ->
 * negative gamma_c -> with phi_i = gamma_c the head points left of the mean. */
static void test_heading_sign_turns_left(void **state)
{
    (void)state;
    sc_ctrl s;
    sc_config c;
    make(&s, &c);
    sc_input in;
    sc_output out;
    base_input(&in, 0u);
    in.start = true;
    in.heading_cmd = (float)(PI_D / 6.0);
    sc_step(&s, &in, &out);
    assert_true(out.heading_err > 0.0f);
    assert_true(fabs((double)out.gamma_c + 0.05 * PI_D / 6.0) <= STEP_TOL);
    /* theta_{i+1} = theta_i - phi_i: a negative bias raises the angle towards the head */
    double th = 0.0, mean = 0.0, head = 0.0;
    for (int k = 0; k < N; k++) {
        mean += th / N;
        head = th;
        if (k < NJ) th -= (double)out.gamma_c;
    }
    assert_true(head > mean); /* head to the left: a head-first robot turns left */
}

static void test_nan_inputs_rejected(void **state)
{
    (void)state;
    sc_ctrl s;
    sc_config c;
    make(&s, &c);
    sc_input in;
    sc_output out;
    base_input(&in, 0u);
    in.start = true;
    sc_step(&s, &in, &out);
    /* a NaN joint angle, yaw, velocity and command: each ignored, last good kept */
    uint32_t t = 0u;
    for (int w = 0; w < 4; w++) {
        sc_reset(&s);
        base_input(&in, t);
        in.start = true;
        sc_step(&s, &in, &out);
        t += 2000u;
        base_input(&in, t);
        in.start = true;
        switch (w) {
        case 0: in.phi[2] = NAN; break;
        case 1: in.imu_yaw = INFINITY; break;
        case 2: in.vel[1] = NAN; break;
        default: in.speed_cmd = NAN; break;
        }
        sc_step(&s, &in, &out);
        assert_true(out.faults & SC_FAULT_BAD_INPUT);
        assert_int_equal(out.mode, SC_MODE_RUNNING);
        for (int j = 0; j < NJ; j++) assert_true(isfinite(out.tau[j]));
        assert_true(isfinite(out.heading) && isfinite(out.speed) && isfinite(out.omega_c));
        assert_true(out.speed_cmd == 0.17f);
    }
    /* a NaN that keeps coming is a stale input: safe stop after the timeout */
    sc_reset(&s);
    t = 0u;
    for (int k = 0; k < 20; k++, t += 2000u) {
        base_input(&in, t);
        in.start = true;
        if (k > 0) in.imu_yaw = NAN;
        sc_step(&s, &in, &out);
    }
    assert_int_equal(out.mode, SC_MODE_SAFE_STOP);
    assert_true(out.faults & SC_FAULT_SENSOR_TIMEOUT);
}

static void test_command_limits(void **state)
{
    (void)state;
    sc_ctrl s;
    sc_config c;
    make(&s, &c);
    sc_input in;
    sc_output out;
    base_input(&in, 0u);
    in.speed_cmd = 5.0f;
    sc_step(&s, &in, &out);
    assert_true(out.faults & SC_FAULT_CMD_LIMITED);
    assert_true(out.speed_cmd == c.speed_cmd_max);
    base_input(&in, 2000u);
    in.speed_cmd = -1.0f; /* the gait does not run backwards */
    sc_step(&s, &in, &out);
    assert_true(out.faults & SC_FAULT_CMD_LIMITED);
    assert_true(out.speed_cmd == 0.0f);
    base_input(&in, 4000u);
    in.heading_cmd = (float)(3.0 * PI_D); /* a direction: same as pi */
    sc_step(&s, &in, &out);
    assert_false(out.faults & SC_FAULT_CMD_LIMITED);
    assert_true(fabs(fabs((double)out.heading_err) - PI_D) <= 1e-5);
}

/* Safe stop: the reference shrinks to straight joints over stop_ramp with the phase
 * frozen, then the PD holds the joints straight; with no joint data the torques are 0. */
static void test_safe_stop(void **state)
{
    (void)state;
    sc_ctrl s;
    sc_config c;
    make(&s, &c);
    c.stop_ramp = 0.1f; /* 50 periods */
    assert_int_equal(sc_init(&s, &c), SC_OK);
    sc_input in;
    sc_output out;
    uint32_t t = 0u;
    for (int k = 0; k < 100; k++, t += 2000u) { /* run 0.2 s */
        base_input(&in, t);
        in.start = true;
        sc_step(&s, &in, &out);
    }
    assert_int_equal(out.mode, SC_MODE_RUNNING);
    float prev[NJ];
    for (int j = 0; j < NJ; j++) prev[j] = out.phi_ref[j];
    int k;
    for (k = 0; k < 60; k++, t += 2000u) {
        base_input(&in, t);
        in.stop = true;
        for (int j = 0; j < NJ; j++) in.phi[j] = prev[j]; /* joints where they were told */
        sc_step(&s, &in, &out);
        assert_int_equal(out.mode, SC_MODE_SAFE_STOP);
        assert_true(out.omega_c == 0.0f);
        if (k == 0) { /* the phase advanced once more after the last running period */
            for (int j = 0; j < NJ; j++) prev[j] = out.phi_ref[j];
            continue;
        }
        for (int j = 0; j < NJ; j++) {
            /* monotone towards 0, never overshooting */
            assert_true(fabsf(out.phi_ref[j]) <= fabsf(prev[j]) + (float)STEP_TOL);
            assert_true(out.phi_ref[j] * prev[j] >= 0.0f);
            prev[j] = out.phi_ref[j];
        }
        if (out.gait_scale == 0.0f) break;
    }
    assert_int_equal(k + 1, 50);
    /* straight reference, and the ramp over: the drives are off (safe torque off), a
     * bent joint is not pushed */
    base_input(&in, t);
    in.phi[1] = 0.2f;
    sc_step(&s, &in, &out);
    for (int j = 0; j < NJ; j++) assert_true(out.phi_ref[j] == 0.0f && out.tau[j] == 0.0f);
    /* the joints go silent: no feedback, so no torque (limp) after the timeout */
    for (int m = 0; m < 15; m++) {
        t += 2000u;
        base_input(&in, t);
        in.joints_fresh = 0u;
        sc_step(&s, &in, &out);
    }
    assert_true(out.faults & SC_FAULT_JOINT_TIMEOUT);
    for (int j = 0; j < NJ; j++) assert_true(out.tau[j] == 0.0f);
}

/* Safe stop bounds the torque whatever the joints do: |tau| <= s tau_max / 4, s the ramp,
 * while the same joints drive a running controller to tau_max.  Joints swinging at up to
 * 3 rad and 25 rad/s (a limp robot shaken, or feedback late after a stall). */
static void test_safe_stop_torque_bounded(void **state)
{
    (void)state;
    sc_ctrl s;
    sc_config c;
    make(&s, &c);
    sc_input in;
    sc_output out;
    uint32_t t = 0u;
    float run_max = 0.0f;
    for (int k = 0; k < 100; k++, t += 2000u) {
        base_input(&in, t);
        in.start = true;
        for (int j = 0; j < NJ; j++) {
            in.phi[j] = 3.0f * sinf(0.37f * (float)(k + 7 * j));
            in.phi_rate[j] = 25.0f * cosf(0.37f * (float)(k + 7 * j));
        }
        sc_step(&s, &in, &out);
        for (int j = 0; j < NJ; j++) run_max = fmaxf(run_max, fabsf(out.tau[j]));
    }
    assert_true(run_max == c.tau_max); /* running: these joints saturate the drives */
    const float bound = SC_STOP_TAU_FRACTION * c.tau_max;
    assert_true(bound <= 0.5f * c.tau_max);
    float stop_max = 0.0f, prev_scale = 1.0f;
    int k;
    for (k = 0; k < 600; k++, t += 2000u) { /* 1.2 s: the 1 s ramp and after */
        base_input(&in, t);
        in.stop = true;
        for (int j = 0; j < NJ; j++) {
            in.phi[j] = 3.0f * sinf(0.37f * (float)(k + 7 * j));
            in.phi_rate[j] = 25.0f * cosf(0.37f * (float)(k + 7 * j));
        }
        sc_step(&s, &in, &out);
        assert_int_equal(out.mode, SC_MODE_SAFE_STOP);
        assert_true(out.gait_scale <= prev_scale);
        prev_scale = out.gait_scale;
        for (int j = 0; j < NJ; j++) {
            assert_true(fabsf(out.tau[j]) <= out.gait_scale * bound);
            stop_max = fmaxf(stop_max, fabsf(out.tau[j]));
        }
    }
    assert_true(stop_max > 0.9f * bound); /* the bound is what held them */
    assert_true(out.gait_scale == 0.0f);
    for (int j = 0; j < NJ; j++) assert_true(out.tau[j] == 0.0f); /* drives off */
}

static void test_cmd_timeout_stops_and_needs_new_start(void **state)
{
    (void)state;
    sc_ctrl s;
    sc_config c;
    make(&s, &c);
    sc_input in;
    sc_output out;
    uint32_t t = 0xfff00000u; /* the clock wraps during the run */
    base_input(&in, t);
    in.start = true;
    sc_step(&s, &in, &out);
    int k = 0;
    while (out.mode == SC_MODE_RUNNING && k < 1000) {
        t += 2000u;
        base_input(&in, t);
        in.fresh = SC_IN_IMU | SC_IN_VEL; /* navigation silent */
        in.start = true;
        sc_step(&s, &in, &out);
        k++;
    }
    assert_int_equal(out.mode, SC_MODE_SAFE_STOP);
    assert_true(out.faults & SC_FAULT_CMD_TIMEOUT);
    assert_int_equal(k, 251); /* first period past 0.5 s */
    /* commands back, start still held: stays stopped until a new request */
    for (int m = 0; m < 600; m++) {
        t += 2000u;
        base_input(&in, t);
        in.start = true;
        sc_step(&s, &in, &out);
    }
    assert_int_equal(out.mode, SC_MODE_SAFE_STOP);
    t += 2000u;
    base_input(&in, t);
    sc_step(&s, &in, &out);
    t += 2000u;
    base_input(&in, t);
    in.start = true;
    sc_step(&s, &in, &out);
    assert_int_equal(out.mode, SC_MODE_RUNNING);
}

/* The PI option through sc_step: a robot that does not move (v_t = 0 against 0.17)
 * winds omega_c up to omega_max and stops there; the integral then holds. */
static void test_speed_pi_through_step(void **state)
{
    (void)state;
    sc_ctrl s;
    sc_config c;
    sc_config_default(&c, N);
    c.speed_law = SC_LAW_PI;
    c.k_omega = 1.0f;
    c.ki_omega = 5.0f;
    assert_int_equal(sc_init(&s, &c), SC_OK);
    sc_input in;
    sc_output out;
    float prev = 0.0f;
    uint32_t t = 0u;
    int k;
    for (k = 0; k < 5000; k++, t += 2000u) {
        base_input(&in, t);
        in.start = true;
        sc_step(&s, &in, &out);
        assert_true(out.omega_c >= prev); /* grows monotonically with the integral */
        prev = out.omega_c;
        if (out.omega_c >= c.omega_max) break;
    }
    /* P part 2 pi (1 + 0.17); the integral adds 2 pi 5 * 0.17 t: omega_max = 6 pi at
     * t = (3 - 1.17) / 0.85 = 2.15 s, 1076 periods */
    assert_true(k > 1000 && k < 1150);
    assert_true(out.omega_c == c.omega_max);
    const float integ = s.speed_law.integ;
    for (int m = 0; m < 500; m++, t += 2000u) {
        base_input(&in, t);
        in.start = true;
        sc_step(&s, &in, &out);
    }
    assert_true(s.speed_law.integ == integ); /* anti-windup: no growth at the limit */
    /* and the P law with the same gains stays at 2 pi (1 + 0.17) */
    c.speed_law = SC_LAW_P;
    assert_int_equal(sc_init(&s, &c), SC_OK);
    base_input(&in, 0u);
    in.start = true;
    for (int m = 0; m < 100; m++) sc_step(&s, &in, &out);
    assert_true(fabs((double)out.omega_c - 2.0 * PI_D * 1.17) <= 1e-5);
}

static void test_tau_saturation_flagged(void **state)
{
    (void)state;
    sc_ctrl s;
    sc_config c;
    make(&s, &c);
    sc_input in;
    sc_output out;
    base_input(&in, 0u);
    in.start = true;
    /* joint 0 far above its reference (0 at psi = 0) and moving up fast:
     * 1.25 (0 - 1.5) + 0.1 (3.3 - 20) = -3.5 N m, clipped to -2 */
    in.phi[0] = 1.5f;
    in.phi_rate[0] = 20.0f;
    sc_step(&s, &in, &out);
    assert_true(out.faults & SC_FAULT_TAU_SATURATED);
    assert_true(out.tau[0] == -c.tau_max);
    base_input(&in, 2000u);
    sc_step(&s, &in, &out);
    assert_false(out.faults & SC_FAULT_TAU_SATURATED);
}

static void test_reset_and_uninitialised(void **state)
{
    (void)state;
    sc_ctrl s;
    sc_config c;
    make(&s, &c);
    sc_input in;
    sc_output out;
    base_input(&in, 0u);
    in.start = true;
    sc_step(&s, &in, &out);
    assert_int_equal(out.mode, SC_MODE_RUNNING);
    sc_reset(&s);
    base_input(&in, 2000u);
    sc_step(&s, &in, &out);
    assert_int_equal(out.mode, SC_MODE_IDLE);
    assert_true(s.cfg.kp == c.kp); /* configuration kept */
    /* a zeroed instance that never went through sc_init: drives off, flagged */
    sc_ctrl z;
    memset(&z, 0, sizeof z);
    base_input(&in, 0u);
    in.start = true;
    sc_step(&z, &in, &out);
    assert_int_equal(out.mode, SC_MODE_IDLE);
    assert_true(out.faults & SC_FAULT_BAD_INPUT);
    for (int j = 0; j < NJ; j++) assert_true(out.tau[j] == 0.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_is_the_paper),
        cmocka_unit_test(test_init_refuses_each_bad_parameter),
        cmocka_unit_test(test_idle_outputs_nothing),
        cmocka_unit_test(test_running_follows_eq7_and_eq9),
        cmocka_unit_test(test_heading_sign_turns_left),
        cmocka_unit_test(test_nan_inputs_rejected),
        cmocka_unit_test(test_command_limits),
        cmocka_unit_test(test_safe_stop),
        cmocka_unit_test(test_safe_stop_torque_bounded),
        cmocka_unit_test(test_cmd_timeout_stops_and_needs_new_start),
        cmocka_unit_test(test_speed_pi_through_step),
        cmocka_unit_test(test_tau_saturation_flagged),
        cmocka_unit_test(test_reset_and_uninitialised),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
