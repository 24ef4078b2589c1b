/* range_sensor.c: simulated head-mounted range sensor and body clearance (range_sensor.h). */
#include "snakeplant/range_sensor.h"
#include "snakeplant/sp_rng.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.141592653589793238463

void sp_range_cfg_default(sp_range_cfg *cfg)
{
    cfg->fov = PI;
    cfg->resolution = PI / 180.0;
    cfg->range_max = 1.5;
    cfg->noise_sd = 0.005;
    cfg->seed = 1;
    cfg->mount = NAN;
}

/* Standard normal by Box-Muller, both values used. */
static double normal(sp_range_sensor *s)
{
    if (s->have_spare) {
        s->have_spare = 0;
        return s->spare;
    }
    double u1 = sp_rng_u01_open(s->rng), u2 = sp_rng_u01_open(s->rng);
    double r = sqrt(-2.0 * log(u1));
    s->spare = r * sin(2.0 * PI * u2);
    s->have_spare = 1;
    return r * cos(2.0 * PI * u2);
}

void sp_range_reset(sp_range_sensor *s)
{
    sp_rng_seed(s->rng, s->cfg.seed);
    s->have_spare = 0;
    s->spare = 0.0;
}

int sp_range_init(sp_range_sensor *s, const sp_range_cfg *cfg, char *err, size_t errlen)
{
    const char *bad = NULL;
    if (!(cfg->fov > 0 && cfg->fov <= 2 * PI + 1e-12))
        bad = "sensor.fov_deg (0 < fov <= 360)";
    else if (!(cfg->resolution > 0 && cfg->resolution <= cfg->fov))
        bad = "sensor.resolution_deg (0 < resolution <= fov)";
    else if (!(cfg->range_max > 0 && isfinite(cfg->range_max)))
        bad = "sensor.range (> 0)";
    else if (!(cfg->noise_sd >= 0 && isfinite(cfg->noise_sd)))
        bad = "sensor.noise_sd (>= 0)";
    else if (!isnan(cfg->mount) && !isfinite(cfg->mount))
        bad = "sensor.mount";
    int n = 0;
    if (!bad) {
        double q = cfg->fov / cfg->resolution;
        /* a full circle has no duplicate beam at +-pi */
        n = cfg->fov >= 2 * PI - 1e-12 ? (int)floor(q + 1e-9) : (int)floor(q + 1e-9) + 1;
        if (n > SP_RANGE_MAX_BEAMS)
            bad = "sensor.resolution_deg (more than 1081 beams)";
    }
    if (bad) {
        snprintf(err, errlen, "range sensor setting %s out of range", bad);
        return -1;
    }
    memset(s, 0, sizeof *s);
    s->cfg = *cfg;
    s->n_beams = n;
    s->angle_min = cfg->fov >= 2 * PI - 1e-12 ? -PI : -0.5 * (n - 1) * cfg->resolution;
    sp_range_reset(s);
    return 0;
}

/* sp_ray_circle with the beam direction's cos and sin given (ca, sa = cos a, sin a). */
static double ray_circle_cs(const double o[2], double ca, double sa, const sp_circle *c)
{
    /* |o + t u - c|^2 = r^2, u = (cos a, sin a): t^2 + 2 b t + k = 0 */
    double wx = o[0] - c->x, wy = o[1] - c->y;
    double b = ca * wx + sa * wy;
    double k = wx * wx + wy * wy - c->r * c->r;
    if (k <= 0.0)
        return 0.0; /* inside (or on) the circle */
    double disc = b * b - k;
    if (disc < 0.0 || b >= 0.0)
        return INFINITY; /* misses, or the circle is behind */
    /* the nearer root, in the form that does not cancel: t = k / (-b + sqrt(disc)) */
    return k / (-b + sqrt(disc));
}

double sp_ray_circle(const double o[2], double a, const sp_circle *c)
{
    return ray_circle_cs(o, cos(a), sin(a), c);
}

/* Beam culling of sp_range_scan_pose.  A beam at angle theta from the direction to an
 * obstacle's centre (distance D from the sensor, radius r) passes the centre at D sin theta;
 * it misses the circle by CULL_MISS or more when |theta| >= asin((r + CULL_MISS) / D), and
 * when |theta| >= pi/2 + CULL_BEHIND the circle lies behind it (b > 0 by far more than its
 * rounding): ray_circle_cs gives INFINITY for both, as the exact test would.  An obstacle
 * whose nearest point is beyond range_max + CULL_MISS cannot return a range below range_max.
 * The beams that may hit are found per obstacle from the beam angles' arithmetic sequence,
 * widened by a beam on each side; only they run the exact test, so every range (and every
 * draw of the noise) is the one of testing every beam against every obstacle. */
#define CULL_MISS 1e-5   /* m per m of D (and 1e-5 m): far above the rounding of disc = b^2 - k */
#define CULL_BEHIND 1e-6 /* rad: far above the rounding of b                                 */

/* Marks in hit[] the beams that may meet obstacle c from o (beam i at a0 + i res). */
static void mark_beams(const double o[2], double a0, double res, int n, const sp_circle *c,
                       double range_max, unsigned char *hit)
{
    const double wx = c->x - o[0], wy = c->y - o[1];
    const double dist = hypot(wx, wy);
    const double miss = CULL_MISS * (1.0 + dist);
    if (!(dist - c->r <= range_max + miss))
        return; /* beyond range (or not finite: then the exact test below never runs for it) */
    if (!(dist * cos(CULL_BEHIND) >= c->r + miss)) {
        memset(hit, 1, (size_t)n); /* at (or in) the circle: every beam exactly */
        return;
    }
    const double half = asin((c->r + miss) / dist);
    double th0 = fmod(a0 - atan2(wy, wx), 2.0 * PI); /* beam 0 from the centre direction */
    if (th0 > PI)
        th0 -= 2.0 * PI;
    else if (th0 <= -PI)
        th0 += 2.0 * PI;
    for (int turn = 0; turn < 2; turn++) { /* theta_i = th0 + i res - 2 pi turn */
        const double base = th0 - 2.0 * PI * turn;
        double lo = ceil((-half - base) / res) - 1.0, hi = floor((half - base) / res) + 1.0;
        if (lo < 0.0)
            lo = 0.0;
        if (hi > n - 1)
            hi = n - 1;
        if (lo <= hi) /* (false for NaN: an angle that is not finite meets nothing) */
            for (int i = (int)lo; i <= (int)hi; i++)
                hit[i] = 1;
    }
}

int sp_range_scan_pose(sp_range_sensor *s, const double pose[3], const sp_circle *obs,
                       int n_obs, double *ranges)
{
    const double o[2] = {pose[0], pose[1]};
    unsigned char hit[SP_RANGE_MAX_BEAMS];
    memset(hit, 0, (size_t)s->n_beams);
    for (int k = 0; k < n_obs; k++)
        mark_beams(o, pose[2] + s->angle_min, s->cfg.resolution, s->n_beams, &obs[k],
                   s->cfg.range_max, hit);
    for (int i = 0; i < s->n_beams; i++) {
        if (!hit[i]) {
            ranges[i] = s->cfg.range_max; /* every obstacle misses, or is out of range */
            continue;
        }
        double a = pose[2] + s->angle_min + i * s->cfg.resolution;
        const double ca = cos(a), sa = sin(a); /* once per beam, for every obstacle */
        double best = INFINITY;
        for (int k = 0; k < n_obs; k++) {
            double t = ray_circle_cs(o, ca, sa, &obs[k]);
            if (t < best)
                best = t;
        }
        if (best < s->cfg.range_max) {
            if (s->cfg.noise_sd > 0.0) {
                best += s->cfg.noise_sd * normal(s);
                if (best < 0.0)
                    best = 0.0;
            }
            ranges[i] = best < s->cfg.range_max ? best : s->cfg.range_max;
        } else {
            ranges[i] = s->cfg.range_max;
        }
    }
    return s->n_beams;
}

void sp_range_pose(const sp_range_sensor *s, const sk_model *m, const sk_data *d, double pose[3])
{
    int head = m->n - 1;
    const double *lp = sk_link_states(m, d) + SK_LINK_STATE * head; /* the head's centre */
    double mount = isnan(s->cfg.mount) ? m->half_len[head] : s->cfg.mount;
    pose[0] = lp[0] + mount * cos(lp[2]);
    pose[1] = lp[1] + mount * sin(lp[2]);
    pose[2] = lp[2];
}

int sp_range_scan(sp_range_sensor *s, const sk_model *m, const sk_data *d,
                  const sp_circle *obs, int n_obs, double pose[3], double *ranges)
{
    double p[3];
    sp_range_pose(s, m, d, p);
    if (pose)
        memcpy(pose, p, sizeof p);
    return sp_range_scan_pose(s, p, obs, n_obs, ranges);
}

/* sp_rect_circle_distance with the axis' cos and sin given (ct, st = cos th, sin th). */
static double rect_circle_cs(const double c[2], double ct, double st, double hl, double hw,
                             const sp_circle *o)
{
    /* the circle's centre in the rectangle's frame */
    double dx = o->x - c[0], dy = o->y - c[1];
    double u = fabs(ct * dx + st * dy), v = fabs(-st * dx + ct * dy);
    double ex = u - hl, ey = v - hw;
    double d;
    if (ex > 0.0 || ey > 0.0)
        d = hypot(ex > 0.0 ? ex : 0.0, ey > 0.0 ? ey : 0.0); /* outside: to the nearest edge/corner */
    else
        d = ex > ey ? ex : ey; /* inside: minus the depth to the nearest edge */
    return d - o->r;
}

double sp_rect_circle_distance(const double c[2], double th, double hl, double hw,
                               const sp_circle *o)
{
    return rect_circle_cs(c, cos(th), sin(th), hl, hw, o);
}

/* Every link's centre and the cos and sin of its angle from the kernel's per-state cache
 * (sk_link_states: one walk of the chain per state, not one per link).  The pair whose
 * centres are nearest is measured first; then a pair is skipped when a lower bound of its
 * distance, |centre - obstacle| - (half diagonal) - r, exceeds the best so far by more
 * than BOUND_MARGIN: it could not be the smallest.  Equal distances go to the first pair
 * in link-then-obstacle order, so the result (value, link, obstacle) is that of comparing
 * every pair in that order. */
#define BOUND_MARGIN 1e-9 /* m; far above the rounding of the bound and of the distance */
double sp_body_clearance(const sk_model *m, const sk_data *d, const sp_circle *obs, int n_obs,
                         int *link, int *obstacle)
{
    double best = INFINITY;
    int bl = -1, bo = -1;
    if (n_obs > 0) {
        const double *ls = sk_link_states(m, d);
        double near = INFINITY;
        int ni = 0, nk = 0;
        for (int i = 0; i < m->n; i++)
            for (int k = 0; k < n_obs; k++) {
                const double *lp = ls + SK_LINK_STATE * i;
                const double dx = obs[k].x - lp[0], dy = obs[k].y - lp[1];
                const double d2 = dx * dx + dy * dy;
                if (d2 < near) {
                    near = d2;
                    ni = i;
                    nk = k;
                }
            }
        for (int pass = 0; pass < 2; pass++)
            for (int i = pass ? 0 : ni; i < (pass ? m->n : ni + 1); i++) {
                const double *lp = ls + SK_LINK_STATE * i;
                const double hl = m->half_len[i], hw = m->half_wid[i];
                const double diag = sqrt(hl * hl + hw * hw);
                for (int k = pass ? 0 : nk; k < (pass ? n_obs : nk + 1); k++) {
                    if (pass && i == ni && k == nk)
                        continue; /* measured first */
                    const double lim = best + diag + obs[k].r + BOUND_MARGIN;
                    if (lim > 0.0) { /* best is finite here (never INFINITY after pass 0) */
                        const double dx = obs[k].x - lp[0], dy = obs[k].y - lp[1];
                        if (dx * dx + dy * dy > lim * lim)
                            continue;
                    }
                    const double dist = rect_circle_cs(lp, lp[6], lp[7], hl, hw, &obs[k]);
                    if (dist < best || (dist == best && (i < bl || (i == bl && k < bo)))) {
                        best = dist;
                        bl = i;
                        bo = k;
                    }
                }
            }
    }
    if (link)
        *link = bl;
    if (obstacle)
        *obstacle = bo;
    return best;
}

double sp_body_clearance_below(const sk_model *m, const sk_data *d, const sp_circle *obs,
                               int n_obs, double limit, int *link, int *obstacle)
{
    if (n_obs <= 0 || !(limit < INFINITY))
        return sp_body_clearance(m, d, obs, n_obs, link, obstacle);
    /* every pair in link-then-obstacle order, the first smallest below limit kept; a pair
     * is skipped when its lower bound (as in sp_body_clearance) exceeds the best so far,
     * limit to begin with, by more than BOUND_MARGIN: it could not be below it */
    const double *ls = sk_link_states(m, d);
    double best = limit;
    int bl = -1, bo = -1;
    for (int i = 0; i < m->n; i++) {
        const double *lp = ls + SK_LINK_STATE * i;
        const double hl = m->half_len[i], hw = m->half_wid[i];
        const double diag = sqrt(hl * hl + hw * hw);
        for (int k = 0; k < n_obs; k++) {
            const double lim = best + diag + obs[k].r + BOUND_MARGIN;
            if (lim > 0.0) {
                const double dx = obs[k].x - lp[0], dy = obs[k].y - lp[1];
                if (dx * dx + dy * dy > lim * lim)
                    continue;
            }
            const double dist = rect_circle_cs(lp, lp[6], lp[7], hl, hw, &obs[k]);
            if (dist < best) {
                best = dist;
                bl = i;
                bo = k;
            }
        }
    }
    if (link)
        *link = bl;
    if (obstacle)
        *obstacle = bo;
    return bl < 0 ? INFINITY : best;
}
