/* test_wire_nodes.c: the plant's bus nodes (plant/nodes): sensor frames as the
 * controller's port decodes them, yaw of many turns, the command source's timing (first
 * frame starts, repeats at its period, sends on change; the SYNC flags the periods that
 * carried one), the lockstep completeness rule,
 * torque hold and the joint nodes' command watchdog. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "snakeplant/nodes.h"
#include "snakectl/sc_port.h"

#define N6 6
#define J6 5
/* half a count of the signal's resolution (plus float rounding far below it) */
#define HALF(res) (0.5001 * (double)(res))

static void test_sense_decodes_in_port(void **state)
{
    (void)state;
    sp_nodes s;
    sp_nodes_init(&s, N6, 50);
    sc_port p;
    sc_port_init(&p, N6, 0);
    const double phi[J6] = { 0.1, -0.2, 0.3, -0.4, 0.5 }, rate[J6] = { 1, -2, 3, -4, 5 };
    const double yaw = 7.0 * 6.283185307179586 + 0.25; /* seven turns and a quarter radian */
    const double vel[2] = { 0.17, -0.02 };
    sw_frame f[SP_NODES_MAX_TX];
    int n = sp_nodes_sense(&s, phi, rate, yaw, 1.5, vel, f);
    assert_int_equal(n, J6 + 2);
    for (int i = 0; i < n; i++) assert_int_equal(sc_port_rx(&p, &f[i]), SW_OK);
    sc_input in;
    sc_port_input(&p, &in);
    for (int j = 0; j < J6; j++) {
        assert_float_equal(in.phi[j], phi[j], HALF(SW_RES_ANGLE));
        assert_float_equal(in.phi_rate[j], rate[j], HALF(SW_RES_RATE));
    }
    /* the wire carries yaw modulo 2 pi with its resolution kept */
    assert_float_equal(in.imu_yaw, 0.25, HALF(SW_RES_YAW));
    assert_float_equal(in.vel[0], 0.17, HALF(SW_RES_VEL));
    assert_int_equal(in.joints_fresh, 0x1F);
}

static void test_yaw_unwrap_over_turns(void **state)
{
    (void)state;
    sp_nodes s;
    sp_nodes_init(&s, N6, 50);
    sc_port p;
    sc_port_init(&p, N6, 0);
    const double z[J6] = { 0 }, v[2] = { 0, 0 };
    sw_frame f[SP_NODES_MAX_TX];
    sc_input in;
    /* the robot turns through +-pi repeatedly: the controller's yaw stays continuous */
    for (int k = 0; k <= 400; k++) {
        double yaw = 0.05 * k; /* 20 rad: more than three turns */
        int n = sp_nodes_sense(&s, z, z, yaw, 0, v, f);
        for (int i = 0; i < n; i++) sc_port_rx(&p, &f[i]);
        sc_port_input(&p, &in);
        assert_float_equal(in.imu_yaw, yaw, 4 * SW_RES_YAW);
    }
}

static void test_command_timing(void **state)
{
    (void)state;
    sp_nodes s;
    sp_nodes_init(&s, N6, 50);
    sw_frame f;
    sw_msg m;
    sw_rx rx;
    sw_rx_init(&rx);
    sw_tx ctrl;
    sw_tx_init(&ctrl);
    sw_frame st;
    int sent = 0;
    long first = -1;
    for (long k = 0; k < 200; k++) {
        double h = k < 120 ? 0.5 : 0.7; /* a change at k = 120 */
        const int cmd = sp_nodes_command(&s, k, h, 0.1, &f);
        if (cmd) {
            assert_int_equal(sw_rx_accept(&rx, &f, J6, &m), SW_OK);
            if (first < 0) {
                first = k;
                assert_int_equal(m.u.nav.flags, SW_NAV_FLAG_START);
            } else {
                assert_int_equal(m.u.nav.flags, 0);
            }
            assert_true(k % 50 == 0 || k == 120 || k == 170);
            sent++;
        }
        /* the period's SYNC says whether it carried a command (a lockstep controller
         * waits for a lost one) */
        sw_frame sy;
        sp_nodes_sync(&s, k, &sy);
        assert_int_equal(sw_rx_accept(&rx, &sy, J6, &m), SW_OK);
        assert_int_equal(m.u.sync.step, (uint16_t)k);
        assert_int_equal(m.u.sync.flags, cmd ? SW_SYNC_FLAG_CMD : 0);
        /* the controller reports running after the first command */
        sw_pack_status(&ctrl, &st, 1, 0, (uint16_t)k);
        assert_int_equal(sp_nodes_rx(&s, &st), SW_OK);
    }
    /* 0, 50, 100, 120 (change), 170 (50 after it) */
    assert_int_equal(first, 0);
    assert_int_equal(sent, 5);
    /* a controller that reports idle (restarted) gets START with each command; one in
     * safe stop does not (it resumes only on a new start request) */
    sw_pack_status(&ctrl, &st, 0, 0, 200);
    assert_int_equal(sp_nodes_rx(&s, &st), SW_OK);
    assert_int_equal(sp_nodes_command(&s, 220, 0.7, 0.1, &f), 1);
    assert_int_equal(sw_rx_accept(&rx, &f, J6, &m), SW_OK);
    assert_int_equal(m.u.nav.flags, SW_NAV_FLAG_START);
    sw_pack_status(&ctrl, &st, 2, 0, 221);
    assert_int_equal(sp_nodes_rx(&s, &st), SW_OK);
    assert_int_equal(sp_nodes_command(&s, 270, 0.7, 0.1, &f), 1);
    assert_int_equal(sw_rx_accept(&rx, &f, J6, &m), SW_OK);
    assert_int_equal(m.u.nav.flags, 0);
    /* a new start request: a command at once, with START */
    s.start_request = true;
    assert_int_equal(sp_nodes_command(&s, 271, 0.7, 0.1, &f), 1);
    assert_int_equal(sw_rx_accept(&rx, &f, J6, &m), SW_OK);
    assert_int_equal(m.u.nav.flags, SW_NAV_FLAG_START);
    assert_false(s.start_request);
}

static void test_complete_and_hold(void **state)
{
    (void)state;
    sp_nodes s;
    sp_nodes_init(&s, N6, 50);
    sc_port p;
    sc_port_init(&p, N6, 0);
    sc_output o;
    memset(&o, 0, sizeof o);
    for (int j = 0; j < J6; j++) o.tau[j] = 0.1f * (float)(j + 1);
    sc_input in;
    memset(&in, 0, sizeof in);
    sw_frame f[SC_PORT_MAX_TX];
    int n = sc_port_output(&p, &o, &in, 7, true, f);
    /* everything but the status: not complete */
    for (int i = 0; i < n - 1; i++) assert_int_equal(sp_nodes_rx(&s, &f[i]), SW_OK);
    assert_false(sp_nodes_complete(&s, 7, true));
    assert_int_equal(sp_nodes_rx(&s, &f[n - 1]), SW_OK);
    assert_true(sp_nodes_complete(&s, 7, true));
    assert_false(sp_nodes_complete(&s, 8, true)); /* the echo must be this step's */
    assert_float_equal(s.tau[4], 0.5, HALF(SW_RES_TORQUE));
    sp_nodes_take(&s);
    assert_false(sp_nodes_complete(&s, 7, false));
    assert_float_equal(s.tau[4], 0.5, HALF(SW_RES_TORQUE)); /* held */
    /* without telemetry: torques and status suffice */
    n = sc_port_output(&p, &o, &in, 8, false, f);
    for (int i = 0; i < n; i++) sp_nodes_rx(&s, &f[i]);
    assert_true(sp_nodes_complete(&s, 8, false));
    assert_false(sp_nodes_complete(&s, 8, true));
}

/* Lockstep staging: an answer whose status was lost never lends frames to the next.  The
 * plant repeats step 8 while the controller's answer to its repeat of step 7 is still on
 * the way: that late answer (step 7) loses its status and the answer to step 8 its first
 * torque group.  Taking what is staged at step 8's status would mix the two (the torques
 * of step 7 on joints 1-3); the step must stay incomplete until the answer comes again
 * whole, and then hold only step 8's values. */
static int answer(sc_port *p, long k, float tau0, sw_frame *f)
{
    sc_output o;
    memset(&o, 0, sizeof o);
    for (int j = 0; j < J6; j++) o.tau[j] = tau0 * (float)(j + 1);
    sc_input in;
    memset(&in, 0, sizeof in);
    return sc_port_output(p, &o, &in, (uint16_t)k, true, f);
}

static void test_stage_one_answer(void **state)
{
    (void)state;
    /* which of the late answer's frames survive: its torques; its torques and all but
     * one telemetry value; only its telemetry */
    const int keep[3][2] = { { 0, 2 }, { 0, 12 }, { 2, 13 } };
    for (int c = 0; c < 3; c++) {
        sp_nodes s;
        sp_nodes_init(&s, N6, 50);
        sc_port p;
        sc_port_init(&p, N6, 0);
        sw_frame a[SC_PORT_MAX_TX], b[SC_PORT_MAX_TX];
        int na = answer(&p, 7, 0.1f, a);
        int nb = answer(&p, 8, -0.2f, b);
        assert_int_equal(na, 2 + 11 + 1); /* 2 torque groups, 11 telemetry, status */
        s.want_step = 8;
        for (int i = keep[c][0]; i < keep[c][1]; i++) assert_int_equal(sp_nodes_rx(&s, &a[i]), SW_OK);
        for (int i = 1; i < nb; i++) assert_int_equal(sp_nodes_rx(&s, &b[i]), SW_OK);
        assert_true(s.status_seen && s.status_step == 8); /* its status was taken */
        assert_false(sp_nodes_complete(&s, 8, true));
        /* the plant repeats; the controller sends the same answer again (fresh counters) */
        for (int i = 0; i < nb; i++) sw_protect(&p.tx, &b[i]);
        for (int i = 0; i < nb; i++) assert_int_equal(sp_nodes_rx(&s, &b[i]), SW_OK);
        assert_true(sp_nodes_complete(&s, 8, true));
        for (int j = 0; j < J6; j++)
            assert_float_equal(s.tau[j], -0.2 * (double)(j + 1), HALF(SW_RES_TORQUE));
    }
}

/* The controller's torque frames for step k, every joint commanded tau0 * (j + 1). */
static void deliver(sp_nodes *s, sc_port *p, long k, float tau0)
{
    sc_output o;
    memset(&o, 0, sizeof o);
    for (int j = 0; j < J6; j++) o.tau[j] = tau0 * (float)(j + 1);
    sc_input in;
    memset(&in, 0, sizeof in);
    sw_frame f[SC_PORT_MAX_TX];
    int n = sc_port_output(p, &o, &in, (uint16_t)k, false, f);
    for (int i = 0; i < n; i++) assert_int_equal(sp_nodes_rx(s, &f[i]), SW_OK);
}

static void test_watchdog_stops_stale_torque(void **state)
{
    (void)state;
    sp_nodes s;
    sp_nodes_init(&s, N6, 50);
    assert_int_equal(s.wd_periods, SP_NODES_WATCHDOG_DEFAULT);
    const long T = SP_NODES_WATCHDOG_DEFAULT;
    sc_port p;
    sc_port_init(&p, N6, 0);
    double tau[J6];
    /* before any command: no torque, and nothing counted as stopped */
    sp_nodes_apply(&s, tau);
    for (int j = 0; j < J6; j++) assert_true(tau[j] == 0.0);
    assert_int_equal(s.wd_stopped, 0);
    /* a command: applied for its period and held for T - 1 more, then no drive */
    deliver(&s, &p, 1, 0.1f);
    for (long age = 0; age < T; age++) {
        sp_nodes_apply(&s, tau);
        assert_float_equal(tau[4], 0.5, HALF(SW_RES_TORQUE));
    }
    for (long more = 0; more < 4; more++) {
        sp_nodes_apply(&s, tau);
        for (int j = 0; j < J6; j++) assert_true(tau[j] == 0.0);
    }
    assert_int_equal(s.wd_trips, J6);        /* each joint stopped once */
    assert_int_equal(s.wd_stopped, 4 * J6);  /* for 4 periods */
    /* a fresh command drives again at once */
    deliver(&s, &p, 2, -0.2f);
    sp_nodes_apply(&s, tau);
    assert_float_equal(tau[0], -0.2, HALF(SW_RES_TORQUE));
    /* one joint's command only: that joint drives, the others stay stopped */
    sp_nodes_apply(&s, tau);
    sp_nodes_apply(&s, tau);
    sp_nodes_apply(&s, tau); /* age T: all stopped, second trip of each */
    assert_int_equal(s.wd_trips, 2 * J6);
    sw_frame f;
    float one[SW_TORQUE_PER_FRAME] = { 0.3f, 0.3f, 0.3f };
    sw_pack_torque(&p.tx, &f, 0, one, SW_TORQUE_PER_FRAME);
    assert_int_equal(sp_nodes_rx(&s, &f), SW_OK);
    sp_nodes_apply(&s, tau);
    for (int j = 0; j < SW_TORQUE_PER_FRAME; j++) assert_float_equal(tau[j], 0.3, HALF(SW_RES_TORQUE));
    for (int j = SW_TORQUE_PER_FRAME; j < J6; j++) assert_true(tau[j] == 0.0);
}

static void test_watchdog_off_holds(void **state)
{
    (void)state;
    sp_nodes s;
    sp_nodes_init(&s, N6, 50);
    sp_nodes_set_watchdog(&s, 0);
    sc_port p;
    sc_port_init(&p, N6, 0);
    deliver(&s, &p, 1, 0.1f);
    double tau[J6];
    for (int k = 0; k < 1000; k++) sp_nodes_apply(&s, tau);
    assert_float_equal(tau[4], 0.5, HALF(SW_RES_TORQUE)); /* held however old */
    assert_int_equal(s.wd_trips, 0);
    /* a timeout of one period: applied for the period it came for only */
    sp_nodes_set_watchdog(&s, 1);
    deliver(&s, &p, 2, 0.1f);
    sp_nodes_apply(&s, tau);
    assert_float_equal(tau[4], 0.5, HALF(SW_RES_TORQUE));
    sp_nodes_apply(&s, tau);
    assert_true(tau[4] == 0.0);
}

/* Every joint gets its own torque, through the controller's frames, the joint nodes'
 * receive path and sp_nodes_apply (what the plant drives), for chains of 2 to the most
 * links the controller takes: distinct values (sign and size differ per joint), so a
 * dropped, swapped or zeroed joint shows.  Joint index 3 (the first joint of the second
 * torque frame) is asserted by name as well. */
static void test_every_joint_torque(void **state)
{
    (void)state;
    const int sizes[] = { 2, 4, 5, 6, 7, 10, SC_MAX_LINKS };
    for (size_t c = 0; c < sizeof sizes / sizeof sizes[0]; c++) {
        const int n_links = sizes[c], nj = n_links - 1;
        sp_nodes s;
        sp_nodes_init(&s, n_links, 50);
        sc_port p;
        sc_port_init(&p, n_links, 0);
        sc_output o;
        memset(&o, 0, sizeof o);
        for (int j = 0; j < nj; j++) o.tau[j] = (j % 2 ? -1.0f : 1.0f) * 0.01f * (float)(j + 1);
        sc_input in;
        memset(&in, 0, sizeof in);
        sw_frame f[SC_PORT_MAX_TX];
        for (long k = 1; k <= 3; k++) { /* three periods: each applies that period's torques */
            for (int j = 0; j < nj; j++) o.tau[j] *= -1.0f;
            int n = sc_port_output(&p, &o, &in, (uint16_t)k, false, f);
            for (int i = 0; i < n; i++) assert_int_equal(sp_nodes_rx(&s, &f[i]), SW_OK);
            assert_true(sp_nodes_complete(&s, k, false));
            double tau[SW_MAX_JOINTS];
            for (int j = 0; j < SW_MAX_JOINTS; j++) tau[j] = 99.0;
            sp_nodes_apply(&s, tau);
            for (int j = 0; j < nj; j++) {
                if (fabs(tau[j] - (double)o.tau[j]) > HALF(SW_RES_TORQUE))
                    fail_msg("%d links, period %ld: joint %d drives %.5f N m, commanded %.5f",
                             n_links, k, j, tau[j], (double)o.tau[j]);
            }
            if (nj > 3) assert_float_equal(tau[3], (double)o.tau[3], HALF(SW_RES_TORQUE));
            for (int j = nj; j < SW_MAX_JOINTS; j++) assert_true(tau[j] == 99.0); /* untouched */
            assert_false(sp_nodes_complete(&s, k, false)); /* taken */
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sense_decodes_in_port),
        cmocka_unit_test(test_yaw_unwrap_over_turns),
        cmocka_unit_test(test_command_timing),
        cmocka_unit_test(test_complete_and_hold),
        cmocka_unit_test(test_stage_one_answer),
        cmocka_unit_test(test_watchdog_stops_stale_torque),
        cmocka_unit_test(test_watchdog_off_holds),
        cmocka_unit_test(test_every_joint_torque),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
