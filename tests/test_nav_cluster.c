/* test_nav_cluster.c: scan clustering, least-squares fits and the online map merge. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "snakenav/cluster.h"

/* Noise-free hits are exact to rounding; the fits are a handful of flops on O(1) numbers. */
#define TOL_EXACT 1e-9
/* Sums merged at another reference point differ from direct sums only by rounding. */
#define TOL_SUMS 1e-9

/* Test-side ray-circle (independent of the plant's sensor): first hit or range_max. */
static double ray_circle(double ox, double oy, double a, double cx, double cy, double r, double rmax)
{
    double ux = cos(a), uy = sin(a), wx = ox - cx, wy = oy - cy;
    double b = ux * wx + uy * wy, c = wx * wx + wy * wy - r * r, disc = b * b - c;
    if (disc < 0)
        return rmax;
    double t = -b - sqrt(disc);
    return t >= 0 && t < rmax ? t : rmax;
}

/* Scan from (ox, oy, th) over +-60 deg at 0.5 deg of up to two circles (r <= 0: absent). */
static void make_scan(sn_scan *s, double ox, double oy, double th, const double circ[][3], int nc)
{
    memset(s, 0, sizeof *s);
    s->x = ox;
    s->y = oy;
    s->theta = th;
    s->range_max = 3.0;
    s->angle_inc = 0.5 * 3.14159265358979323846 / 180;
    s->n = 241;
    s->angle_min = -0.5 * (s->n - 1) * s->angle_inc;
    for (int i = 0; i < s->n; i++) {
        double a = th + s->angle_min + i * s->angle_inc, best = s->range_max;
        for (int k = 0; k < nc; k++) {
            double d = ray_circle(ox, oy, a, circ[k][0], circ[k][1], circ[k][2], s->range_max);
            if (d < best)
                best = d;
        }
        s->ranges[i] = best;
    }
}

static void test_one_circle_fits(void **st)
{
    (void)st;
    const double c[1][3] = {{1.0, 0.2, 0.1}};
    sn_scan s;
    make_scan(&s, 0, 0, 0, c, 1);
    sn_point pts[SN_SCAN_MAX];
    int beam[SN_SCAN_MAX];
    int np = sn_scan_points(&s, pts, beam, SN_SCAN_MAX);
    assert_true(np > 5);
    for (int i = 0; i < np; i++) /* every hit lies on the circle */
        assert_true(fabs(hypot(pts[i].x - 1.0, pts[i].y - 0.2) - 0.1) < TOL_EXACT);
    sn_cluster_cfg cfg;
    sn_cluster_cfg_default(&cfg);
    sn_cluster cl[8];
    assert_int_equal(sn_cluster_points(&cfg, pts, beam, np, cl, 8), 1);
    assert_int_equal(cl[0].count, np);
    /* centroid of the near arc: between the arc and the centre, on the sensor's side */
    double dc = hypot(cl[0].cx - 1.0, cl[0].cy - 0.2);
    assert_true(dc > 0.01 && dc < 0.1);
    assert_true(hypot(cl[0].cx, cl[0].cy) < hypot(1.0, 0.2));
    /* the circle fit recovers centre and radius */
    cfg.fit = SN_FIT_CIRCLE;
    assert_int_equal(sn_cluster_points(&cfg, pts, beam, np, cl, 8), 1);
    assert_true(fabs(cl[0].cx - 1.0) < TOL_EXACT && fabs(cl[0].cy - 0.2) < TOL_EXACT);
    assert_true(fabs(cl[0].r - 0.1) < TOL_EXACT);
}

static void test_gap_rule_splits(void **st)
{
    (void)st;
    const double c[2][3] = {{1.0, 0.25, 0.1}, {1.0, -0.25, 0.1}};
    sn_scan s;
    make_scan(&s, 0, 0, 0, c, 2);
    sn_point pts[SN_SCAN_MAX];
    int beam[SN_SCAN_MAX];
    int np = sn_scan_points(&s, pts, beam, SN_SCAN_MAX);
    sn_cluster_cfg cfg;
    sn_cluster_cfg_default(&cfg);
    sn_cluster cl[8];
    assert_int_equal(sn_cluster_points(&cfg, pts, beam, np, cl, 8), 2);
    /* hand-made points: spacing 0.04 joins, 0.06 splits (gap 0.05), skipped beams split */
    sn_point p[6] = {{0, 0}, {0.04, 0}, {0.08, 0}, {0.14, 0}, {0.18, 0}, {0.22, 0}};
    int b[6] = {0, 1, 2, 3, 4, 5};
    assert_int_equal(sn_cluster_points(&cfg, p, b, 6, cl, 8), 2);
    assert_int_equal(cl[0].count, 3);
    assert_int_equal(cl[1].count, 3);
    int b2[6] = {0, 1, 2, 3, 4, 5 + SN_CLUSTER_MAX_SKIP + 1};
    for (int i = 0; i < 6; i++) /* now all within the gap, but the last beam is too far on */
        p[i].x = 0.04 * i;
    assert_int_equal(sn_cluster_points(&cfg, p, b2, 6, cl, 8), 1); /* 5 + a 1-point cluster dropped */
    assert_int_equal(cl[0].count, 5);
}

static void test_lsq_merge_matches_direct(void **st)
{
    (void)st;
    sn_lsq a, b, all;
    sn_lsq_init(&a, 1.0, 2.0);
    sn_lsq_init(&b, -3.0, 0.5);
    sn_lsq_init(&all, 1.0, 2.0);
    for (int i = 0; i < 20; i++) {
        double x = 0.3 * i - 1.0, y = 0.1 * i * i - 0.7;
        sn_lsq_add(i % 2 ? &a : &b, x, y);
        sn_lsq_add(&all, x, y);
    }
    sn_lsq_merge(&a, &b);
    const double *pa = &a.n, *pc = &all.n;
    for (int k = 0; k < 10; k++)
        assert_true(fabs(pa[k] - pc[k]) < TOL_SUMS * (1.0 + fabs(pc[k])));
}

/* An obstacle's radius is the largest distance from its centre to a stored hit (docs/nav.md),
 * recomputed here over every hit: bit for bit what the map reports. */
static void assert_radius_is_farthest_hit(const sn_obstacle *o)
{
    double rmax = 0.0;
    for (int i = 0; i < o->n_pts; i++) {
        const double d = hypot(o->pts[i].x - o->cx, o->pts[i].y - o->cy);
        if (d > rmax)
            rmax = d;
    }
    assert_true(o->n_pts > 1);
    assert_true(o->r == rmax);
}

static void test_map_merges_across_scans(void **st)
{
    (void)st;
    const double c[2][3] = {{2.5, 0.27, 0.075}, {2.5, -0.6, 0.075}};
    sn_cluster_cfg cfg;
    sn_cluster_cfg_default(&cfg);
    cfg.fit = SN_FIT_CIRCLE;
    sn_map *m = sn_map_new(&cfg);
    assert_non_null(m);
    sn_scan s;
    for (int k = 0; k < 20; k++) { /* driving past, seeing more of both circles */
        make_scan(&s, 1.5 + 0.08 * k, 0.0, 0.0, c, 2);
        s.t = k;
        sn_map_add_scan(m, &s);
    }
    assert_int_equal(m->n, 2);
    for (int j = 0; j < 2; j++) {
        int k = m->obs[j].cy > 0 ? 0 : 1;
        assert_true(fabs(m->obs[j].cx - c[k][0]) < TOL_EXACT * 100);
        assert_true(fabs(m->obs[j].cy - c[k][1]) < TOL_EXACT * 100);
        assert_true(fabs(m->obs[j].r - c[k][2]) < TOL_EXACT * 100);
        assert_true(m->obs[j].n_pts <= cfg.max_points);
        assert_radius_is_farthest_hit(&m->obs[j]);
    }
    sn_map_free(m);
}

static void test_map_fuses_bridged_obstacles_and_thins(void **st)
{
    (void)st;
    sn_cluster_cfg cfg;
    sn_cluster_cfg_default(&cfg);
    cfg.max_points = 8;
    sn_map *m = sn_map_new(&cfg);
    assert_non_null(m);
    /* two short walls seen separately, then one scan seeing the whole wall bridges them */
    sn_scan s;
    memset(&s, 0, sizeof s);
    s.range_max = 5;
    s.angle_inc = 0.01;
    s.n = 101;
    s.angle_min = -0.5;
    for (int pass = 0; pass < 3; pass++) {
        for (int i = 0; i < s.n; i++) {
            double a = s.angle_min + i * s.angle_inc;
            int seen = pass == 2 || (pass == 0 ? a < -0.2 : a > 0.2);
            s.ranges[i] = seen ? 1.0 / cos(a) : s.range_max; /* the wall x = 1 */
        }
        sn_map_add_scan(m, &s);
        assert_int_equal(m->n, pass == 1 ? 2 : 1);
    }
    assert_true(m->obs[0].hits > 101);
    assert_true(m->obs[0].n_pts <= 8 && m->obs[0].keep_every > 1);
    /* the stored hits are thinned but still span the wall: radius near half its length */
    assert_true(m->obs[0].r > 0.4);
    assert_radius_is_farthest_hit(&m->obs[0]);
    sn_map_free(m);
}

static void test_bad_config(void **st)
{
    (void)st;
    sn_cluster_cfg cfg;
    sn_cluster_cfg_default(&cfg);
    cfg.gap = 0;
    assert_null(sn_map_new(&cfg));
    sn_cluster_cfg_default(&cfg);
    cfg.fit = (sn_fit)7;
    assert_null(sn_map_new(&cfg));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_circle_fits),
        cmocka_unit_test(test_gap_rule_splits),
        cmocka_unit_test(test_lsq_merge_matches_direct),
        cmocka_unit_test(test_map_merges_across_scans),
        cmocka_unit_test(test_map_fuses_bridged_obstacles_and_thins),
        cmocka_unit_test(test_bad_config),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
