/* field.c: seeded cluttered-field generator (field.h). */
#include "field.h"
#include "snakeplant/sp_rng.h"

#include <math.h>

/* Uniform in [a, b). */
static double uniform(uint64_t s[4], double a, double b)
{
    return a + (b - a) * sp_rng_u01(s);
}

static double point_segment(double px, double py, const double s[4])
{
    double dx = s[2] - s[0], dy = s[3] - s[1], l2 = dx * dx + dy * dy;
    double t = l2 > 0 ? ((px - s[0]) * dx + (py - s[1]) * dy) / l2 : 0.0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    return hypot(px - (s[0] + t * dx), py - (s[1] + t * dy));
}

int nt_field_wanted(const nt_field_params *p)
{
    if (p->count > 0)
        return p->count;
    double area = (p->box[1] - p->box[0]) * (p->box[3] - p->box[2]);
    return (int)lround(p->density * area);
}

int nt_field_generate(const nt_field_params *p, const double start[4], const double (*wp)[2], int n_wp,
                 sp_circle *out, int cap)
{
    uint64_t s[4];
    sp_rng_seed(s, p->seed);
    int want = nt_field_wanted(p), n = 0;
    if (want > cap)
        want = cap;
    for (int k = 0; k < want; k++) {
        for (int tries = 0; tries < NVF_MAX_TRIES; tries++) {
            sp_circle c;
            c.r = uniform(s, p->r_min, p->r_max);
            c.x = uniform(s, p->box[0], p->box[1]);
            c.y = uniform(s, p->box[2], p->box[3]);
            int ok = point_segment(c.x, c.y, start) > c.r + p->clear_start;
            for (int j = 0; ok && j < n_wp; j++)
                ok = hypot(c.x - wp[j][0], c.y - wp[j][1]) > c.r + p->clear_waypoints;
            for (int j = 0; ok && j < n; j++)
                ok = hypot(c.x - out[j].x, c.y - out[j].y) > c.r + out[j].r + p->min_gap;
            if (ok) {
                out[n++] = c;
                break;
            }
        }
    }
    return n;
}
