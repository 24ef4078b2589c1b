/* test_nav_range_sensor.c: the plant's range sensor (ray-circle, fan of beams, seeded noise,
 * pose on the head link) and the body-obstacle clearance. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "snakeplant/range_sensor.h"

#define PI 3.14159265358979323846
/* Ray-circle distances are a few flops on O(1) numbers. */
#define TOL_GEOM 1e-12
/* Standard deviation estimated from 20000 samples: relative standard error 0.5 %, 4 sigma. */
#define TOL_NOISE_REL 0.02

static void test_ray_circle(void **st)
{
    (void)st;
    const sp_circle c = {2.0, 0.0, 0.5};
    const double o[2] = {0, 0};
    assert_true(fabs(sp_ray_circle(o, 0.0, &c) - 1.5) < TOL_GEOM);
    assert_true(isinf(sp_ray_circle(o, PI, &c)));          /* behind */
    assert_true(isinf(sp_ray_circle(o, PI / 2, &c)));      /* beside */
    /* tangent ray: angle asin(r/d), distance sqrt(d^2 - r^2) */
    double at = asin(0.5 / 2.0) * (1 - 1e-9);
    assert_true(fabs(sp_ray_circle(o, at, &c) - sqrt(4.0 - 0.25)) < 1e-4);
    assert_true(isinf(sp_ray_circle(o, asin(0.5 / 2.0) * (1 + 1e-6), &c)));
    /* oblique hit against the closed form of the nearer root */
    double a = 0.2, b = cos(a) * (-2.0), k = 4.0 - 0.25;
    assert_true(fabs(sp_ray_circle(o, a, &c) - (-b - sqrt(b * b - k))) < TOL_GEOM);
    const double in[2] = {2.1, 0.1};
    assert_true(sp_ray_circle(in, 1.0, &c) == 0.0);
}

static void test_fan_and_noise(void **st)
{
    (void)st;
    sp_range_cfg cfg;
    sp_range_cfg_default(&cfg);
    cfg.noise_sd = 0.0;
    sp_range_sensor s;
    char err[128];
    assert_int_equal(sp_range_init(&s, &cfg, err, sizeof err), 0);
    assert_int_equal(s.n_beams, 181);
    assert_true(fabs(s.angle_min + PI / 2) < TOL_GEOM);
    double r[SP_RANGE_MAX_BEAMS];
    const sp_circle c = {1.0, 1.0, 0.2};
    const double pose[3] = {0, 0, PI / 4}; /* looking straight at it */
    assert_int_equal(sp_range_scan_pose(&s, pose, &c, 1, r), 181);
    assert_true(fabs(r[90] - (sqrt(2.0) - 0.2)) < TOL_GEOM);
    assert_true(r[0] == cfg.range_max && r[180] == cfg.range_max);
    /* beyond range: no return */
    const sp_circle far = {3.0, 3.0, 0.2};
    sp_range_scan_pose(&s, pose, &far, 1, r);
    assert_true(r[90] == cfg.range_max);

    /* noise: same seed same scan, other seed other scan, standard deviation as set */
    cfg.noise_sd = 0.01;
    sp_range_sensor s1, s2, s3;
    sp_range_init(&s1, &cfg, err, sizeof err);
    sp_range_init(&s2, &cfg, err, sizeof err);
    cfg.seed = 99;
    sp_range_init(&s3, &cfg, err, sizeof err);
    double r1[SP_RANGE_MAX_BEAMS], r2[SP_RANGE_MAX_BEAMS], r3[SP_RANGE_MAX_BEAMS];
    sp_range_scan_pose(&s1, pose, &c, 1, r1);
    sp_range_scan_pose(&s2, pose, &c, 1, r2);
    sp_range_scan_pose(&s3, pose, &c, 1, r3);
    assert_memory_equal(r1, r2, sizeof(double) * 181);
    assert_true(r1[90] != r3[90]);
    double sum = 0, sum2 = 0;
    int n = 0;
    for (int k = 0; k < 2000; k++) {
        sp_range_scan_pose(&s1, pose, &c, 1, r1);
        for (int i = 0; i < 181; i++) {
            if (r1[i] >= cfg.range_max)
                continue;
            /* compare each return with the noise-free one */
            double a = pose[2] + s1.angle_min + i * cfg.resolution;
            double e = r1[i] - sp_ray_circle((double[2]){0, 0}, a, &c);
            sum += e;
            sum2 += e * e;
            n++;
        }
    }
    assert_true(n > 20000);
    double mean = sum / n, sd = sqrt(sum2 / n - mean * mean);
    assert_true(fabs(sd - 0.01) < TOL_NOISE_REL * 0.01);
    assert_true(fabs(mean) < 4 * 0.01 / sqrt(n));
    sp_range_reset(&s2);
    sp_range_scan_pose(&s2, pose, &c, 1, r2);
    sp_range_reset(&s3);
    cfg.seed = 1;
    sp_range_init(&s3, &cfg, err, sizeof err);
    sp_range_scan_pose(&s3, pose, &c, 1, r3);
    assert_memory_equal(r2, r3, sizeof(double) * 181); /* reset restarts the sequence */
}

static void test_bad_settings(void **st)
{
    (void)st;
    sp_range_cfg cfg;
    sp_range_sensor s;
    char err[160];
    sp_range_cfg_default(&cfg);
    cfg.fov = 0;
    assert_int_equal(sp_range_init(&s, &cfg, err, sizeof err), -1);
    assert_non_null(strstr(err, "sensor.fov_deg"));
    sp_range_cfg_default(&cfg);
    cfg.resolution = 1e-4;
    assert_int_equal(sp_range_init(&s, &cfg, err, sizeof err), -1);
    assert_non_null(strstr(err, "1081"));
    sp_range_cfg_default(&cfg);
    cfg.noise_sd = -1;
    assert_int_equal(sp_range_init(&s, &cfg, err, sizeof err), -1);
    sp_range_cfg_default(&cfg);
    cfg.fov = 2 * PI; /* full circle: 360 beams, none twice */
    assert_int_equal(sp_range_init(&s, &cfg, err, sizeof err), 0);
    assert_int_equal(s.n_beams, 360);
}

static void test_on_the_plant(void **st)
{
    (void)st;
    sk_model *m = sk_model_new(6);
    char err[128];
    assert_non_null(m);
    assert_int_equal(sk_model_finish(m, err, sizeof err), 0);
    sk_data *d = sk_data_new(m);
    assert_non_null(d);
    /* zero state: straight along +x from the origin, head front end at x = 6 * 0.16 */
    sp_range_cfg cfg;
    sp_range_cfg_default(&cfg);
    cfg.noise_sd = 0;
    sp_range_sensor s;
    sp_range_init(&s, &cfg, err, sizeof err);
    const sp_circle c = {2.0, 0.0, 0.1};
    double pose[3], r[SP_RANGE_MAX_BEAMS];
    sp_range_scan(&s, m, d, &c, 1, pose, r);
    assert_true(fabs(pose[0] - 0.96) < TOL_GEOM && fabs(pose[1]) < TOL_GEOM && fabs(pose[2]) < TOL_GEOM);
    assert_true(fabs(r[90] - (2.0 - 0.1 - 0.96)) < TOL_GEOM);
    /* turn the head link by 90 deg: it now looks along +y from its joint */
    d->q[2 + 5] = PI / 2;
    sp_range_pose(&s, m, d, pose);
    assert_true(fabs(pose[0] - 0.80) < TOL_GEOM && fabs(pose[1] - 0.16) < TOL_GEOM);

    /* clearance: straight body, circle 0.2 m beside link 3's centre */
    d->q[2 + 5] = 0;
    const sp_circle side = {0.4, 0.2, 0.1};
    int link = -1, ob = -1;
    double cl = sp_body_clearance(m, d, &side, 1, &link, &ob);
    assert_true(fabs(cl - (0.2 - 0.025 - 0.1)) < TOL_GEOM);
    assert_int_equal(link, 2);
    assert_int_equal(ob, 0);
    /* beyond the tail's corner: distance to the corner */
    const sp_circle corner = {-0.3, 0.4, 0.1};
    double want = hypot(0.3, 0.4 - 0.025) - 0.1;
    assert_true(fabs(sp_body_clearance(m, d, &corner, 1, &link, NULL) - want) < TOL_GEOM);
    assert_int_equal(link, 0);
    /* overlapping: negative, minus the depth */
    const sp_circle over = {0.4, 0.05, 0.05};  /* centre outside, 0.025 from the edge */
    assert_true(fabs(sp_body_clearance(m, d, &over, 1, NULL, NULL) - (0.025 - 0.05)) < TOL_GEOM);
    const sp_circle inside = {0.4, 0.01, 0.05}; /* centre inside, 0.015 from the edge */
    assert_true(fabs(sp_body_clearance(m, d, &inside, 1, NULL, NULL) - (-0.015 - 0.05)) < TOL_GEOM);
    assert_true(isinf(sp_body_clearance(m, d, NULL, 0, NULL, NULL)));
    sk_data_free(d);
    sk_model_free(m);
}

static uint32_t xs32(uint32_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 17;
    *s ^= *s << 5;
    return *s;
}

static double uni(uint32_t *s, double lo, double hi)
{
    return lo + (hi - lo) * (double)xs32(s) / 4294967296.0;
}

/* sp_body_clearance (one walk, pairs skipped by a bounding circle), sp_body_clearance_below
 * and sp_range_scan (one cos and sin per beam, beams culled by angle) against every pair
 * and every beam, bit for bit: random bodies and fields, obstacles repeated so that equal
 * distances occur (the first pair must win), and one obstacle in three fields tangent to
 * a beam. */
static void test_clearance_and_scan_match_every_pair(void **st)
{
    (void)st;
    sk_model *m = sk_model_new(6);
    char err[128];
    assert_non_null(m);
    assert_int_equal(sk_model_finish(m, err, sizeof err), 0);
    sk_data *d = sk_data_new(m);
    assert_non_null(d);
    sp_range_cfg cfg;
    sp_range_cfg_default(&cfg);
    cfg.noise_sd = 0;
    sp_range_sensor s;
    assert_int_equal(sp_range_init(&s, &cfg, err, sizeof err), 0);
    uint32_t seed = 0x9e3779b9u;
    int ties = 0;
    for (int trial = 0; trial < 3000; trial++) {
        d->q[0] = uni(&seed, -1, 1);
        d->q[1] = uni(&seed, -1, 1);
        d->q[2] = uni(&seed, -PI, PI);
        for (int i = 1; i < 6; i++) d->q[2 + i] = d->q[1 + i] + uni(&seed, -1, 1);
        sp_circle obs[12];
        const int n = 1 + (int)(xs32(&seed) % 12u);
        for (int k = 0; k < n; k++) {
            if (k > 0 && xs32(&seed) % 4u == 0) {
                obs[k] = obs[xs32(&seed) % (uint32_t)k]; /* a repeat: equal distances */
                continue;
            }
            obs[k].x = uni(&seed, -2, 2);
            obs[k].y = uni(&seed, -2, 2);
            obs[k].r = uni(&seed, 0.02, 0.3);
        }
        double best = INFINITY;
        int bl = -1, bo = -1;
        for (int i = 0; i < 6; i++) {
            double lp[3];
            sk_link_pose(m, d, i, lp, NULL);
            for (int k = 0; k < n; k++) {
                const double dist = sp_rect_circle_distance(lp, lp[2], m->half_len[i], m->half_wid[i], &obs[k]);
                ties += dist == best;
                if (dist < best) {
                    best = dist;
                    bl = i;
                    bo = k;
                }
            }
        }
        int link = -2, ob = -2;
        const double cl = sp_body_clearance(m, d, obs, n, &link, &ob);
        assert_memory_equal(&cl, &best, sizeof cl);
        assert_int_equal(link, bl);
        assert_int_equal(ob, bo);
        /* below a limit: the clearance itself, or INFINITY when it is the limit or more;
         * limits far off, at the clearance and a hair either side of it */
        const double limits[] = { INFINITY, 0.0, best, nextafter(best, INFINITY),
                                  nextafter(best, -INFINITY), best + uni(&seed, -0.5, 0.5),
                                  uni(&seed, -0.2, 1.0) };
        for (size_t j = 0; j < sizeof limits / sizeof limits[0]; j++) {
            int lb = -2, obb = -2;
            const double c2 = sp_body_clearance_below(m, d, obs, n, limits[j], &lb, &obb);
            if (best < limits[j]) {
                assert_memory_equal(&c2, &best, sizeof c2);
                assert_int_equal(lb, bl);
                assert_int_equal(obb, bo);
            } else {
                assert_true(c2 >= limits[j]);
            }
        }
        /* one obstacle tangent to a beam of this scan (up to rounding): the beam culling
         * must leave it, and its neighbours, to the exact test */
        if (trial % 3 == 0 && n < 12) {
            double hp[3];
            sp_range_pose(&s, m, d, hp);
            const int bt = (int)(xs32(&seed) % (uint32_t)s.n_beams);
            const double at = hp[2] + s.angle_min + bt * s.cfg.resolution;
            const double dd = uni(&seed, 0.1, 1.6), rr = uni(&seed, 0.02, 0.3);
            const double side = (xs32(&seed) & 1u) ? 1.0 : -1.0;
            const double ac = at + side * asin(rr / dd);
            obs[n].x = hp[0] + dd * cos(ac);
            obs[n].y = hp[1] + dd * sin(ac);
            obs[n].r = rr;
        }
        const int nt = (trial % 3 == 0 && n < 12) ? n + 1 : n;

        double pose[3], r[SP_RANGE_MAX_BEAMS];
        const int nb = sp_range_scan(&s, m, d, obs, nt, pose, r);
        for (int b = 0; b < nb; b++) {
            const double a = pose[2] + s.angle_min + b * s.cfg.resolution;
            double t = INFINITY;
            for (int k = 0; k < nt; k++) {
                const double tk = sp_ray_circle(pose, a, &obs[k]);
                if (tk < t) t = tk;
            }
            const double want = t < cfg.range_max ? t : cfg.range_max;
            assert_memory_equal(&r[b], &want, sizeof want);
        }
    }
    assert_true(ties > 0); /* the repeats did make equal distances */
    sk_data_free(d);
    sk_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ray_circle),
        cmocka_unit_test(test_fan_and_noise),
        cmocka_unit_test(test_bad_settings),
        cmocka_unit_test(test_on_the_plant),
        cmocka_unit_test(test_clearance_and_scan_match_every_pair),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
