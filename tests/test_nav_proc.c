/* test_nav_proc.c: snake-nav's message handling over LCM (memq://, in process): one command
 * per pose with the pose's step, the scan of a period merged before that period's
 * navigation step whatever the arrival order, and the same commands as navigation called
 * directly (the one-process order); a restarted process that hears a repeated pose without
 * the plant's mission state before it (it subscribed between the two) answers from the
 * state of the next repeat, not from its own start. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "nav_proc.h"

#define PI 3.14159265358979323846
#define TC 0.02     /* control period of the test, s */
#define EVERY 5     /* navigation and scans every 5 periods (10 Hz) */
#define PERIODS 4000

static sn_scan scan;
static float franges[SN_SCAN_MAX];

static void sense(double t, double x, double y, double h, const double obs[3])
{
    memset(&scan, 0, sizeof scan);
    scan.t = t;
    scan.x = x + 0.3 * cos(h);
    scan.y = y + 0.3 * sin(h);
    scan.theta = h;
    scan.range_max = 1.5f;
    scan.n = 121;
    scan.angle_inc = (float)(PI / 180);
    scan.angle_min = (float)(-60 * PI / 180);
    for (int i = 0; i < scan.n; i++) {
        double a = scan.theta + scan.angle_min + i * scan.angle_inc, best = scan.range_max;
        double wx = scan.x - obs[0], wy = scan.y - obs[1];
        double b = cos(a) * wx + sin(a) * wy, c = wx * wx + wy * wy - obs[2] * obs[2];
        double disc = b * b - c;
        if (disc >= 0 && -b - sqrt(disc) >= 0 && -b - sqrt(disc) < best)
            best = -b - sqrt(disc);
        franges[i] = (float)best;
        scan.ranges[i] = franges[i];
    }
}

typedef struct { long n; long step[PERIODS]; float heading[PERIODS], speed[PERIODS]; int8_t flags[PERIODS]; int16_t waypoint[PERIODS]; } cmds;
static cmds got;

static void on_cmd(const lcm_recv_buf_t *rb, const char *ch, const snake_nav_cmd_t *m, void *u)
{
    (void)rb;
    (void)ch;
    (void)u;
    if (got.n < PERIODS) {
        got.step[got.n] = (long)m->step;
        got.heading[got.n] = m->heading;
        got.speed[got.n] = m->speed;
        got.flags[got.n] = m->flags;
        got.waypoint[got.n] = m->waypoint;
        got.n++;
    }
}

static void drain(lcm_t *lcm)
{
    while (lcm_handle_timeout(lcm, 0) > 0) {
    }
}

static void config(sn_config *cfg)
{
    sn_nav_config_default(cfg);
    const double wp[2][2] = {{2, 0}, {3, 0.4}};
    cfg->n_waypoints = 2;
    memcpy(cfg->waypoints, wp, sizeof wp);
}

/* Runs the kinematic loop; scan_first: publish the scan before the pose (else after). */
static void run_both(int scan_first)
{
    const double obs[3] = {2.5, 0.27, 0.075};
    sn_config cfg;
    config(&cfg);
    char err[128];
    sn_nav *direct = sn_nav_new(&cfg, err, sizeof err), *viabus = sn_nav_new(&cfg, err, sizeof err);
    assert_non_null(direct);
    assert_non_null(viabus);
    lcm_t *lcm = lcm_create("memq://");
    assert_non_null(lcm);
    nt_proc_state p;
    assert_int_equal(nt_proc_open(&p, lcm, viabus, EVERY, EVERY, NULL), 0);
    snake_nav_cmd_t_subscription_t *sub = snake_nav_cmd_t_subscribe(lcm, NVP_CH_CMD, on_cmd, NULL);
    memset(&got, 0, sizeof got);
    double x = 0, y = 0, h = 0;
    sn_cmd dc = {0};
    long k;
    for (k = 0; k < PERIODS && !sn_nav_done(direct); k++) {
        double t = k * TC;
        sn_pose pose = {t, x, y, h};
        /* the one-process order: scan merged, then the navigation step */
        int due = k % EVERY == 0;
        if (due) {
            sense(t, x, y, h, obs);
            sn_nav_scan(direct, &scan);
            sn_nav_step(direct, &pose, &dc);
            dc.heading = (float)dc.heading;
            dc.speed = (float)dc.speed;
        }
        /* the same through the bus */
        snake_pose_t pm = {.step = k, .t = t, .com = {x, y}, .heading = h, .n_links = 0};
        snake_range_scan_t sm = {.step = k, .t = t, .origin = {scan.x, scan.y, scan.theta},
                                 .angle_min = (float)scan.angle_min, .angle_step = (float)scan.angle_inc,
                                 .range_max = (float)scan.range_max, .n = (int16_t)scan.n, .ranges = franges};
        if (due && scan_first)
            snake_range_scan_t_publish(lcm, NVP_CH_SCAN, &sm);
        snake_pose_t_publish(lcm, NVP_CH_POSE, &pm);
        if (due && !scan_first)
            snake_range_scan_t_publish(lcm, NVP_CH_SCAN, &sm);
        drain(lcm);
        /* one command per pose, this period's, equal to the direct one */
        assert_int_equal(got.n, k + 1);
        assert_int_equal(got.step[k], k);
        assert_true(got.heading[k] == (float)dc.heading);
        assert_true(got.speed[k] == (float)dc.speed);
        /* kinematic follower */
        double e = dc.heading - h, m = 0.2 * TC;
        h += e > m ? m : (e < -m ? -m : e);
        x += dc.speed * TC * cos(h);
        y += dc.speed * TC * sin(h);
    }
    assert_true(sn_nav_done(direct));
    assert_int_equal(sn_nav_decision(direct)->state, SN_MISSION_COMPLETE);
    assert_true(p.done);
    assert_int_equal(got.flags[k - 1], 2); /* the last command says stop */
    assert_int_equal(p.late_scans, 0);
    assert_int_equal(sn_nav_map(viabus)->n, sn_nav_map(direct)->n);
    snake_nav_cmd_t_unsubscribe(lcm, sub);
    nt_proc_close(&p);
    lcm_destroy(lcm);
    sn_nav_free(direct);
    sn_nav_free(viabus);
}

static void test_scan_after_pose(void **st) { (void)st; run_both(0); }
static void test_scan_before_pose(void **st) { (void)st; run_both(1); }

/* One navigation process on an in-memory LCM with a subscriber of its commands (got). */
typedef struct {
    sn_config cfg;
    sn_nav *nav;
    lcm_t *lcm;
    nt_proc_state p;
    snake_nav_cmd_t_subscription_t *sub;
} proc_fixture;

static void fixture_open(proc_fixture *f)
{
    char err[128];
    config(&f->cfg);
    f->nav = sn_nav_new(&f->cfg, err, sizeof err);
    assert_non_null(f->nav);
    f->lcm = lcm_create("memq://");
    assert_non_null(f->lcm);
    assert_int_equal(nt_proc_open(&f->p, f->lcm, f->nav, EVERY, EVERY, NULL), 0);
    f->sub = snake_nav_cmd_t_subscribe(f->lcm, NVP_CH_CMD, on_cmd, NULL);
    memset(&got, 0, sizeof got);
}

static void fixture_close(proc_fixture *f)
{
    snake_nav_cmd_t_unsubscribe(f->lcm, f->sub);
    nt_proc_close(&f->p);
    lcm_destroy(f->lcm);
    sn_nav_free(f->nav);
}

static void test_missing_scan_does_not_block(void **st)
{
    (void)st;
    proc_fixture f;
    fixture_open(&f);
    lcm_t *lcm = f.lcm;
    nt_proc_state *p = &f.p;
    snake_pose_t pm = {.step = 0, .t = 0, .com = {0, 0}, .heading = 0};
    snake_pose_t_publish(lcm, NVP_CH_POSE, &pm);
    drain(lcm);
    assert_int_equal(got.n, 0); /* waits for period 0's scan */
    pm.step = 1;
    pm.t = TC;
    snake_pose_t_publish(lcm, NVP_CH_POSE, &pm); /* period 1: the scan of 0 is not coming */
    drain(lcm);
    assert_int_equal(got.n, 2);
    assert_int_equal(got.step[0], 0);
    assert_int_equal(got.step[1], 1);
    /* the plant publishes period 1's pose again (it did not hear us): the same answer
     * again, no second navigation step */
    snake_pose_t_publish(lcm, NVP_CH_POSE, &pm);
    drain(lcm);
    assert_int_equal(got.n, 3);
    assert_int_equal(got.step[2], 1);
    assert_true(got.heading[2] == got.heading[1] && got.speed[2] == got.speed[1]);
    assert_int_equal(p->repeats, 1);
    assert_int_equal(p->cmds, 2);
    /* a scan for an answered period is dropped and counted */
    snake_range_scan_t sm = {.step = 0, .t = 0, .range_max = 1.5f, .n = 0, .ranges = franges};
    snake_range_scan_t_publish(lcm, NVP_CH_SCAN, &sm);
    drain(lcm);
    assert_int_equal(p->late_scans, 1);
    fixture_close(&f);
}

/* What snake-nav's resume does, as far as the answers show: the waypoint offset. */
static int resumed_at;
static int test_resume(void *ctx, int k)
{
    nt_proc_state *p = ctx;
    resumed_at = k;
    p->wp_offset = k;
    return 0;
}

static void test_restart_between_state_and_pose(void **st)
{
    (void)st;
    proc_fixture f;
    fixture_open(&f);
    lcm_t *lcm = f.lcm;
    nt_proc_state *p = &f.p;
    p->resume = test_resume;
    p->resume_ctx = p;
    resumed_at = -1;
    /* the plant, at step 101 (no scan due), tracking waypoint 1, repeats its pose: the
     * state went out before this process subscribed, the pose after */
    const long k = 101;
    snake_pose_t pm = {.step = k, .t = k * TC, .com = {1.9, 0.05}, .heading = 0.1};
    snake_range_scan_t sm = {.step = k - 1, .t = (k - 1) * TC, .range_max = 1.5f, .n = 0, .ranges = franges};
    snake_range_scan_t_publish(lcm, NVP_CH_SCAN, &sm);
    snake_pose_t_publish(lcm, NVP_CH_POSE, &pm);
    drain(lcm);
    assert_int_equal(got.n, 0); /* no answer from its own start (waypoint 0) */
    assert_int_equal(p->last_scan_step, -1);
    /* the next repeat: the state first, then the pose */
    snake_nav_cmd_t state = {.step = k - 1, .t = (k - 1) * TC, .heading = 0.1f, .speed = 0.1f,
                             .flags = 0, .target = {2.5, 0.2}, .state = 0, .waypoint = 1};
    snake_nav_cmd_t_publish(lcm, NVP_CH_STATE, &state);
    snake_pose_t_publish(lcm, NVP_CH_POSE, &pm);
    drain(lcm);
    assert_int_equal(resumed_at, 1);
    assert_int_equal(got.n, 1);
    assert_int_equal(got.step[0], k);
    assert_int_equal(got.waypoint[0], 1);
    /* a fresh process at the mission's start (step 0, no state: the plant has taken
     * nothing) answers at once */
    char err[128];
    nt_proc_close(p);
    sn_nav_free(f.nav);
    f.nav = sn_nav_new(&f.cfg, err, sizeof err);
    assert_non_null(f.nav);
    assert_int_equal(nt_proc_open(p, lcm, f.nav, EVERY, EVERY, NULL), 0);
    p->resume = test_resume;
    p->resume_ctx = p;
    memset(&got, 0, sizeof got);
    snake_pose_t pm0 = {.step = 0, .t = 0, .com = {0, 0}, .heading = 0};
    snake_pose_t_publish(lcm, NVP_CH_POSE, &pm0);
    snake_range_scan_t sm0 = {.step = 0, .t = 0, .range_max = 1.5f, .n = 0, .ranges = franges};
    snake_range_scan_t_publish(lcm, NVP_CH_SCAN, &sm0);
    drain(lcm);
    assert_int_equal(got.n, 1);
    assert_int_equal(got.step[0], 0);
    assert_int_equal(got.waypoint[0], 0);
    fixture_close(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scan_after_pose),
        cmocka_unit_test(test_scan_before_pose),
        cmocka_unit_test(test_missing_scan_does_not_block),
        cmocka_unit_test(test_restart_between_state_and_pose),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
