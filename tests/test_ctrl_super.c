/* test_ctrl_super.c: supervision: input timeouts on the wrapping uint32 microsecond
 * clock and the mode machine (sc_super.h). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>

#include "snakectl/sc_super.h"

#define NJ 5
#define DT 0.002f
#define ALLJ 0x1fu
#define ALLIN (SC_IN_IMU | SC_IN_VEL | SC_IN_CMD)
#define TO_SENSOR 0.02f /* 20000 us */
#define TO_CMD 0.5f     /* 500000 us */

static void init(sc_super *s, float start_ramp, float stop_ramp)
{
    sc_super_init(s, NJ, DT, TO_SENSOR, TO_CMD, start_ramp, stop_ramp);
}

static void test_never_seen_is_stale(void **state)
{
    (void)state;
    sc_super s;
    init(&s, 0.0f, 0.0f);
    const uint32_t f = sc_super_check(&s, 1000u);
    assert_true(f & SC_FAULT_SENSOR_TIMEOUT);
    assert_true(f & SC_FAULT_JOINT_TIMEOUT);
    assert_true(f & SC_FAULT_CMD_TIMEOUT);
    /* all but one joint: still a joint fault */
    sc_super_arrive(&s, 1000u, ALLJ & ~0x4u, ALLIN, NULL, NULL);
    assert_true(sc_super_check(&s, 1000u) & SC_FAULT_JOINT_TIMEOUT);
    assert_false(sc_super_joints_ok(&s));
    sc_super_arrive(&s, 1000u, 0x4u, 0u, NULL, NULL);
    assert_true(sc_super_check(&s, 1000u) == 0u);
    assert_true(sc_super_joints_ok(&s));
}

static void check_timeouts_from(uint32_t t0)
{
    sc_super s;
    init(&s, 0.0f, 0.0f);
    sc_super_arrive(&s, t0, ALLJ, ALLIN, NULL, NULL);
    assert_true(sc_super_check(&s, t0) == 0u);
    /* exactly at the timeout: still valid; one microsecond later: stale */
    assert_true(sc_super_check(&s, t0 + 20000u) == 0u);
    const uint32_t f = sc_super_check(&s, t0 + 20001u);
    assert_true(f & SC_FAULT_SENSOR_TIMEOUT);
    assert_true(f & SC_FAULT_JOINT_TIMEOUT);
    assert_false(f & SC_FAULT_CMD_TIMEOUT); /* the command has 0.5 s */
    assert_true(sc_super_check(&s, t0 + 500000u) & SC_FAULT_SENSOR_TIMEOUT);
    assert_true(sc_super_check(&s, t0 + 500001u) & SC_FAULT_CMD_TIMEOUT);
    /* stale stays stale even when the clock has gone all the way round and
     * (now - then) is small again: 2^32 us later the age would read 10 us */
    assert_true(sc_super_check(&s, t0 + 10u) & SC_FAULT_SENSOR_TIMEOUT);
    /* a new sample makes it valid again */
    sc_super_arrive(&s, t0 + 600000u, ALLJ, ALLIN, NULL, NULL);
    assert_true(sc_super_check(&s, t0 + 600000u) == 0u);
}

static void test_timeouts(void **state)
{
    (void)state;
    check_timeouts_from(1000u);
}

static void test_timeouts_across_clock_wrap(void **state)
{
    (void)state;
    /* last sample 256 us before the wrap: ages computed modulo 2^32 */
    check_timeouts_from(0xffffff00u);
    sc_super s;
    init(&s, 0.0f, 0.0f);
    sc_super_arrive(&s, 0xfffff000u, ALLJ, ALLIN, NULL, NULL);
    /* 0x1000 + 0x100 = 4352 us later, on the other side of zero: fresh */
    assert_true(sc_super_check(&s, 0x00000100u) == 0u);
    /* a naive signed or unsigned comparison (now > then + timeout) would call this
     * stale or never expire; 24352 us later must be stale */
    assert_true(sc_super_check(&s, 0x00005000u) & SC_FAULT_SENSOR_TIMEOUT);
}

static void test_one_joint_goes_stale(void **state)
{
    (void)state;
    sc_super s;
    init(&s, 0.0f, 0.0f);
    uint32_t t = 0u;
    sc_super_arrive(&s, t, ALLJ, ALLIN, NULL, NULL);
    for (int k = 0; k < 20; k++) { /* joint 3 silent, the rest every 2 ms */
        t += 2000u;
        sc_super_arrive(&s, t, ALLJ & ~0x8u, SC_IN_IMU | SC_IN_VEL, NULL, NULL);
        const uint32_t f = sc_super_check(&s, t);
        if (t <= 20000u) assert_true(f == 0u);
        else assert_true(f == (SC_FAULT_SENSOR_TIMEOUT | SC_FAULT_JOINT_TIMEOUT));
    }
    assert_true(s.joints_valid == (ALLJ & ~0x8u));
}

static void test_modes(void **state)
{
    (void)state;
    sc_super s;
    init(&s, 0.0f, 0.01f); /* stop ramp: 5 periods */
    uint32_t f = sc_super_check(&s, 0u);
    /* start without valid inputs: stays idle */
    assert_true(sc_super_update(&s, true, false, f) == SC_MODE_IDLE);
    assert_true(s.scale == 0.0f);
    sc_super_arrive(&s, 0u, ALLJ, ALLIN, NULL, NULL);
    f = sc_super_check(&s, 0u);
    /* stop wins over start */
    assert_true(sc_super_update(&s, true, true, f) == SC_MODE_IDLE);
    /* a held start request starts once inputs are valid */
    assert_true(sc_super_update(&s, true, false, f) == SC_MODE_RUNNING);
    assert_true(s.scale == 1.0f);
    assert_true(s.scale_rate == 0.0f); /* a jump, not a ramp: no rate fed forward */
    /* stop: safe stop with a linear ramp to 0 in 5 periods */
    assert_true(sc_super_update(&s, true, true, f) == SC_MODE_SAFE_STOP);
    assert_true(fabsf(s.scale - 0.8f) <= 4.0f * FLT_EPSILON);
    assert_true(fabsf(s.scale_rate + 100.0f) <= 1e-3f); /* -1 / 0.01 s */
    for (int k = 0; k < 2; k++) sc_super_update(&s, true, false, f);
    sc_super_update(&s, false, false, f);
    assert_true(s.scale > 0.0f); /* 0.2 left */
    /* a new start request during the ramp is refused; the ramp ends in 5 periods */
    assert_true(sc_super_update(&s, true, false, f) == SC_MODE_SAFE_STOP);
    assert_true(s.scale == 0.0f);
    /* the held request does not restart it... */
    assert_true(sc_super_update(&s, true, false, f) == SC_MODE_SAFE_STOP);
    /* ...a new one does */
    sc_super_update(&s, false, false, f);
    assert_true(sc_super_update(&s, true, false, f) == SC_MODE_RUNNING);
    /* a timeout while running: safe stop */
    assert_true(sc_super_update(&s, true, false, SC_FAULT_CMD_TIMEOUT) == SC_MODE_SAFE_STOP);
    /* and no restart while the fault lasts, even on a new request after the ramp */
    for (int k = 0; k < 10; k++) sc_super_update(&s, false, false, SC_FAULT_CMD_TIMEOUT);
    assert_true(sc_super_update(&s, true, false, SC_FAULT_CMD_TIMEOUT) == SC_MODE_SAFE_STOP);
    sc_super_reset(&s);
    assert_true(s.mode == SC_MODE_IDLE && s.scale == 0.0f && s.valid == 0u);
}

static void test_start_ramp(void **state)
{
    (void)state;
    sc_super s;
    init(&s, 0.1f, 0.0f); /* 50 periods up, stop at once */
    sc_super_arrive(&s, 0u, ALLJ, ALLIN, NULL, NULL);
    const uint32_t f = sc_super_check(&s, 0u);
    float last = 0.0f;
    int k;
    for (k = 1; k <= 60; k++) {
        sc_super_update(&s, true, false, f);
        assert_true(s.scale >= last);
        last = s.scale;
        if (s.scale >= 1.0f) break;
    }
    assert_true(k == 50); /* 0.1 s / 2 ms periods, exactly (last half step snapped) */
    sc_super_update(&s, true, true, f);
    assert_true(s.mode == SC_MODE_SAFE_STOP && s.scale == 0.0f && s.scale_rate == 0.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_never_seen_is_stale),
        cmocka_unit_test(test_timeouts),
        cmocka_unit_test(test_timeouts_across_clock_wrap),
        cmocka_unit_test(test_one_joint_goes_stale),
        cmocka_unit_test(test_modes),
        cmocka_unit_test(test_start_ramp),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
