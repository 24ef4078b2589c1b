/* test_values_link.c: snake-run's in-memory bus carrying a period's values (bus.carry
 * "values", tools/run/bus_link.c) against the same bus carrying the encoded frames
 * ("frames"), period by period, on inputs no shipped scenario produces: sensor readings
 * far beyond the wire's limits and NaN, a yaw of many turns and one too large for the
 * IMU frame's count, commands that change every period or never, torques beyond 3 N m
 * and NaN, every mode and fault byte.  The controller's input (every field, bit for bit),
 * the torques the joints drive and the link's summary must be the same.  Independent of
 * the values path: the reference is the codec's packers, the in-memory bus, the port's
 * receive check and the nodes' decoder. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bus_link.h"
#include "loop.h"

#define PERIODS 4000 /* 8 s at 500 Hz: many command changes, wraps and saturations */

static const scn_section *const sections[] = { &run_bus_section };

static int load(scn_scenario *s, const char *json)
{
    char err[SCN_ERR_LEN];
    int rc = scn_load_string(s, json, "t.json", sections, 1, err, sizeof err);
    if (rc) print_error("%s\n", err);
    if (rc == 0) run_fill_defaults(s);
    return rc;
}

static uint64_t rng = 0x9E3779B97F4A7C15ull;
static double uniform(double lo, double hi)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return lo + (hi - lo) * (double)(rng >> 11) * (1.0 / 9007199254740992.0);
}

/* A reading: mostly within the wire's range, sometimes beyond it, sometimes NaN. */
static double reading(double typical, double beyond)
{
    const double u = uniform(0.0, 1.0);
    if (u < 0.03) return NAN;
    if (u < 0.15) return uniform(-beyond, beyond);
    return uniform(-typical, typical);
}

static void same_bits(const void *a, const void *b, size_t n, const char *what, long k)
{
    if (memcmp(a, b, n) != 0) fail_msg("period %ld: %s differs between values and frames", k, what);
}

static void same_input(const sc_input *a, const sc_input *b, int nj, long k)
{
    same_bits(&a->t_us, &b->t_us, sizeof a->t_us, "t_us", k);
    same_bits(a->phi, b->phi, (size_t)nj * sizeof(float), "phi", k);
    same_bits(a->phi_rate, b->phi_rate, (size_t)nj * sizeof(float), "phi_rate", k);
    same_bits(&a->joints_fresh, &b->joints_fresh, sizeof a->joints_fresh, "joints_fresh", k);
    same_bits(&a->imu_yaw, &b->imu_yaw, sizeof a->imu_yaw, "imu_yaw", k);
    same_bits(&a->imu_rate, &b->imu_rate, sizeof a->imu_rate, "imu_rate", k);
    same_bits(a->vel, b->vel, sizeof a->vel, "vel", k);
    same_bits(&a->heading_cmd, &b->heading_cmd, sizeof a->heading_cmd, "heading_cmd", k);
    same_bits(&a->speed_cmd, &b->speed_cmd, sizeof a->speed_cmd, "speed_cmd", k);
    same_bits(&a->fresh, &b->fresh, sizeof a->fresh, "fresh", k);
    same_bits(a->t_rx_joint, b->t_rx_joint, (size_t)nj * sizeof(uint32_t), "t_rx_joint", k);
    same_bits(a->t_rx_in, b->t_rx_in, sizeof a->t_rx_in, "t_rx_in", k);
    if (a->rx_stamped != b->rx_stamped) fail_msg("period %ld: rx_stamped differs", k);
    if (a->start != b->start) fail_msg("period %ld: start differs", k);
    if (a->stop != b->stop) fail_msg("period %ld: stop differs", k);
}

static void strip_carry(json_t *j)
{
    assert_non_null(json_object_get(j, "carry"));
    json_object_del(j, "carry");
}

static void run_pair(const char *robot)
{
    char values_json[512], frames_json[512];
    snprintf(values_json, sizeof values_json, "{%s}", robot);
    snprintf(frames_json, sizeof frames_json, "{%s, \"bus\": {\"carry\": \"frames\"}}", robot);
    scn_scenario sv, sf;
    assert_int_equal(load(&sv, values_json), 0);
    assert_int_equal(load(&sf, frames_json), 0);
    run_link lv, lf;
    char err[256];
    assert_int_equal(run_bus_open(&lv, &sv, err, sizeof err), 0);
    assert_int_equal(run_bus_open(&lf, &sf, err, sizeof err), 0);
    const int nj = sv.robot.links - 1;
    run_sensors se;
    memset(&se, 0, sizeof se);
    se.nj = nj;
    double yaw = 0.0, hc = 0.3, vc = 0.1;
    for (long k = 0; k < PERIODS; k++) {
        for (int j = 0; j < nj; j++) {
            se.phi[j] = reading(1.5, 6.0);        /* the wire: +-3.1416 rad */
            se.phi_rate[j] = reading(10.0, 80.0); /* +-30 rad/s */
        }
        /* the yaw walks over many turns; now and then one beyond the frame's count, NaN */
        yaw += uniform(-0.5, 0.5);
        const double u = uniform(0.0, 1.0);
        se.imu_yaw = u < 0.01 ? NAN : u < 0.02 ? uniform(-1e7, 1e7) : yaw;
        se.imu_rate = reading(5.0, 60.0);
        se.vel[0] = reading(0.5, 8.0);           /* +-3 m/s */
        se.vel[1] = reading(0.5, 8.0);
        /* commands: held for a while, changed, beyond the wire's range, NaN */
        if (uniform(0.0, 1.0) < 0.05) hc = reading(3.0, 60.0);  /* +-32 rad */
        if (uniform(0.0, 1.0) < 0.05) vc = reading(0.3, 2.0);   /* [0, 1] m/s */
        sc_input iv, iff;
        memset(&iv, 0, sizeof iv);
        memset(&iff, 0, sizeof iff);
        if (lv.to_ctrl(lv.self, &se, hc, vc, k, &iv, err, sizeof err)) fail_msg("values: %s", err);
        if (lf.to_ctrl(lf.self, &se, hc, vc, k, &iff, err, sizeof err)) fail_msg("frames: %s", err);
        same_input(&iv, &iff, nj, k);
        sc_output out;
        memset(&out, 0, sizeof out);
        for (int j = 0; j < nj; j++) out.tau[j] = (float)reading(1.0, 10.0); /* +-3 N m */
        out.mode = (sc_mode)(k < 50 ? SC_MODE_IDLE : (int)uniform(0.0, 2.999));
        out.faults = (uint32_t)uniform(0.0, 600.0);
        double tv[SC_MAX_JOINTS], tf[SC_MAX_JOINTS];
        if (lv.to_plant(lv.self, &out, nj, k, tv, err, sizeof err)) fail_msg("values: %s", err);
        if (lf.to_plant(lf.self, &out, nj, k, tf, err, sizeof err)) fail_msg("frames: %s", err);
        same_bits(tv, tf, (size_t)nj * sizeof(double), "the joints' torques", k);
    }
    json_t *jv = lv.summary(lv.self), *jf = lf.summary(lf.self);
    assert_string_equal(json_string_value(json_object_get(jv, "carry")), "values");
    assert_string_equal(json_string_value(json_object_get(jf, "carry")), "frames");
    strip_carry(jv);
    strip_carry(jf);
    if (!json_equal(jv, jf)) {
        char *a = json_dumps(jv, JSON_SORT_KEYS), *b = json_dumps(jf, JSON_SORT_KEYS);
        fail_msg("summaries differ:\n values %s\n frames %s", a, b);
    }
    json_decref(jv);
    json_decref(jf);
    run_bus_close(&lv);
    run_bus_close(&lf);
    scn_free(&sv);
    scn_free(&sf);
}

/* The paper's robot (6 links, 2 torque groups) and one with a short last group. */
static void test_values_equal_frames_paper_robot(void **state)
{
    (void)state;
    run_pair("\"timing\": {\"duration\": 10}");
}

static void test_values_equal_frames_ten_links(void **state)
{
    (void)state;
    run_pair("\"timing\": {\"duration\": 10}, \"robot\": {\"links\": 10}");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_values_equal_frames_paper_robot),
        cmocka_unit_test(test_values_equal_frames_ten_links),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
