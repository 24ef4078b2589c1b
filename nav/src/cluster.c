/* cluster.c: scan hits -> clusters (gap rule) -> obstacle map merged online.
 * The rules are stated in snakenav/cluster.h. */
#include "snakenav/cluster.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void sn_cluster_cfg_default(sn_cluster_cfg *cfg)
{
    cfg->gap = 0.05;
    cfg->min_points = 3;
    cfg->fit = SN_FIT_CENTROID;
    cfg->merge_gap = 0.05;
    cfg->max_obstacles = 64;
    cfg->max_points = 1024;
}

int sn_scan_points(const sn_scan *s, sn_point *pts, int *beam, int cap)
{
    int k = 0;
    int n = s->n < SN_SCAN_MAX ? s->n : SN_SCAN_MAX;
    for (int i = 0; i < n && k < cap; i++) {
        double r = s->ranges[i];
        if (!isfinite(r) || r < 0.0 || r >= s->range_max)
            continue;
        double a = s->theta + s->angle_min + i * s->angle_inc;
        pts[k].x = s->x + r * cos(a);
        pts[k].y = s->y + r * sin(a);
        beam[k] = i;
        k++;
    }
    return k;
}

void sn_lsq_init(sn_lsq *s, double ox, double oy)
{
    memset(s, 0, sizeof *s);
    s->ox = ox;
    s->oy = oy;
}

void sn_lsq_add(sn_lsq *s, double x, double y)
{
    double u = x - s->ox, v = y - s->oy;
    s->n += 1.0;
    s->sx += u;
    s->sy += v;
    s->sxx += u * u;
    s->syy += v * v;
    s->sxy += u * v;
    s->sxxx += u * u * u;
    s->syyy += v * v * v;
    s->sxxy += u * u * v;
    s->sxyy += u * v * v;
}

/* Moves src's sums to dst's reference point (binomial expansion) and adds them. */
void sn_lsq_merge(sn_lsq *dst, const sn_lsq *src)
{
    double a = src->ox - dst->ox, b = src->oy - dst->oy; /* u' = u + a, v' = v + b */
    double n = src->n, sx = src->sx, sy = src->sy;
    double sxx = src->sxx, syy = src->syy, sxy = src->sxy;
    dst->n += n;
    dst->sx += sx + a * n;
    dst->sy += sy + b * n;
    dst->sxx += sxx + 2 * a * sx + a * a * n;
    dst->syy += syy + 2 * b * sy + b * b * n;
    dst->sxy += sxy + a * sy + b * sx + a * b * n;
    dst->sxxx += src->sxxx + 3 * a * sxx + 3 * a * a * sx + a * a * a * n;
    dst->syyy += src->syyy + 3 * b * syy + 3 * b * b * sy + b * b * b * n;
    /* (u+a)^2 (v+b) = u^2 v + b u^2 + 2a uv + 2ab u + a^2 v + a^2 b */
    dst->sxxy += src->sxxy + b * sxx + 2 * a * sxy + 2 * a * b * sx + a * a * sy + a * a * b * n;
    /* (u+a) (v+b)^2 = u v^2 + a v^2 + 2b uv + 2ab v + b^2 u + a b^2 */
    dst->sxyy += src->sxyy + a * syy + 2 * b * sxy + 2 * a * b * sy + b * b * sx + a * b * b * n;
}

/* Solves the 3x3 system A z = y by Cramer's rule; returns -1 when (near) singular. */
static int solve3(const double A[3][3], const double y[3], double z[3])
{
    double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1])
               - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0])
               + A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    double scale = fabs(A[0][0] * A[1][1] * A[2][2]) + 1e-300;
    /* relative singularity: collinear hits make the circle fit meaningless */
    if (!(fabs(det) > 1e-12 * scale))
        return -1;
    for (int c = 0; c < 3; c++) {
        double M[3][3];
        memcpy(M, A, sizeof M);
        for (int r = 0; r < 3; r++)
            M[r][c] = y[r];
        z[c] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1])
              - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
              + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) / det;
    }
    return 0;
}

int sn_lsq_centre(const sn_lsq *s, sn_fit fit, double c[2])
{
    if (s->n <= 0.0) {
        c[0] = s->ox;
        c[1] = s->oy;
        return -1;
    }
    /* argmin_c sum |p - c|^2 = mean */
    c[0] = s->ox + s->sx / s->n;
    c[1] = s->oy + s->sy / s->n;
    if (fit == SN_FIT_CENTROID)
        return 0;
    if (s->n < 3.0)
        return -1;
    /* Kasa: min sum (u^2 + v^2 + D u + E v + F)^2, normal equations; centre = -(D, E)/2 */
    const double A[3][3] = {{s->sxx, s->sxy, s->sx}, {s->sxy, s->syy, s->sy}, {s->sx, s->sy, s->n}};
    const double y[3] = {-(s->sxxx + s->sxyy), -(s->sxxy + s->syyy), -(s->sxx + s->syy)};
    double z[3];
    if (solve3(A, y, z) != 0)
        return -1;
    c[0] = s->ox - z[0] / 2;
    c[1] = s->oy - z[1] / 2;
    return 0;
}

void sn_fit_points(const sn_point *pts, int n, sn_fit fit, double c[2], double *r)
{
    sn_lsq s;
    sn_lsq_init(&s, n > 0 ? pts[0].x : 0.0, n > 0 ? pts[0].y : 0.0);
    for (int i = 0; i < n; i++)
        sn_lsq_add(&s, pts[i].x, pts[i].y);
    sn_lsq_centre(&s, fit, c);
    double rmax = 0.0;
    for (int i = 0; i < n; i++) {
        double d = hypot(pts[i].x - c[0], pts[i].y - c[1]);
        if (d > rmax)
            rmax = d;
    }
    *r = rmax;
}

int sn_cluster_points(const sn_cluster_cfg *cfg, const sn_point *pts, const int *beam, int n,
                      sn_cluster *out, int cap)
{
    int k = 0, start = 0;
    for (int i = 1; i <= n; i++) {
        int split = (i == n);
        if (!split) {
            double d = hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y);
            split = (beam[i] - beam[i - 1] > SN_CLUSTER_MAX_SKIP + 1) || d > cfg->gap;
        }
        if (!split)
            continue;
        int count = i - start;
        if (count >= cfg->min_points && count > 0 && k < cap) {
            double c[2], r;
            sn_fit_points(pts + start, count, cfg->fit, c, &r);
            out[k].cx = c[0];
            out[k].cy = c[1];
            out[k].r = r;
            out[k].first = start;
            out[k].count = count;
            k++;
        }
        start = i;
    }
    return k;
}

sn_map *sn_map_new(const sn_cluster_cfg *cfg)
{
    if (!cfg || !(cfg->gap > 0) || cfg->min_points < 1 || !(cfg->merge_gap >= 0) ||
        cfg->max_obstacles < 1 || cfg->max_points < 4 ||
        (cfg->fit != SN_FIT_CENTROID && cfg->fit != SN_FIT_CIRCLE))
        return NULL;
    sn_map *m = calloc(1, sizeof *m);
    if (!m)
        return NULL;
    m->cfg = *cfg;
    m->obs = calloc((size_t)cfg->max_obstacles, sizeof *m->obs);
    m->pool = calloc((size_t)cfg->max_obstacles * (size_t)cfg->max_points, sizeof *m->pool);
    m->scan_pts = calloc(SN_SCAN_MAX, sizeof *m->scan_pts);
    m->scan_beam = calloc(SN_SCAN_MAX, sizeof *m->scan_beam);
    m->scan_cl = calloc(SN_SCAN_MAX, sizeof *m->scan_cl);
    if (!m->obs || !m->pool || !m->scan_pts || !m->scan_beam || !m->scan_cl) {
        sn_map_free(m);
        return NULL;
    }
    sn_map_clear(m);
    return m;
}

void sn_map_free(sn_map *m)
{
    if (!m)
        return;
    free(m->obs);
    free(m->pool);
    free(m->scan_pts);
    free(m->scan_beam);
    free(m->scan_cl);
    free(m);
}

void sn_map_clear(sn_map *m)
{
    m->n = 0;
    m->dropped = 0;
    for (int i = 0; i < m->cfg.max_obstacles; i++) {
        memset(&m->obs[i], 0, sizeof m->obs[i]);
        m->obs[i].pts = m->pool + (size_t)i * (size_t)m->cfg.max_points;
        m->obs[i].keep_every = 1;
    }
}

/* Offers a hit to an obstacle's stored set, thinning it by half when full. */
static void store_point(const sn_map *m, sn_obstacle *o, sn_point p)
{
    long idx = o->offered++;
    if (idx % o->keep_every != 0)
        return;
    if (o->n_pts == m->cfg.max_points) {
        int j = 0;
        for (int i = 0; i < o->n_pts; i += 2)
            o->pts[j++] = o->pts[i];
        o->n_pts = j;
        o->keep_every *= 2;
        if (idx % o->keep_every != 0)
            return;
    }
    o->pts[o->n_pts++] = p;
}

#define REFIT_MARGIN 1e-9 /* relative; the roundings are below 1e-15 */
static void refit(const sn_map *m, sn_obstacle *o)
{
    double c[2];
    sn_lsq_centre(&o->lsq, m->cfg.fit, c);
    /* the largest hypot; a point whose squared distance is below rmax^2 (1 - REFIT_MARGIN)
     * is nearer than rmax by far more than the roundings of d2 and of hypot, so it is not
     * measured (the same rmax, bit for bit) */
    double rmax = 0.0, skip2 = 0.0;
    for (int i = 0; i < o->n_pts; i++) {
        const double dx = o->pts[i].x - c[0], dy = o->pts[i].y - c[1];
        if (dx * dx + dy * dy < skip2)
            continue;
        double d = hypot(dx, dy);
        if (d > rmax) {
            rmax = d;
            skip2 = rmax * rmax * (1.0 - REFIT_MARGIN);
        }
    }
    o->cx = c[0];
    o->cy = c[1];
    o->r = rmax;
}

/* Fuses obstacle b into a (b's slot is then reused by the last obstacle). */
static void fuse(sn_map *m, int a, int b)
{
    sn_obstacle *oa = &m->obs[a], *ob = &m->obs[b];
    sn_lsq_merge(&oa->lsq, &ob->lsq);
    oa->hits += ob->hits;
    if (ob->t_first < oa->t_first)
        oa->t_first = ob->t_first;
    for (int i = 0; i < ob->n_pts; i++)
        store_point(m, oa, ob->pts[i]);
    refit(m, oa);
    int last = m->n - 1;
    if (b != last) {
        sn_point *keep = ob->pts;
        sn_obstacle *ol = &m->obs[last];
        memcpy(keep, ol->pts, (size_t)ol->n_pts * sizeof *keep);
        *ob = *ol;
        ob->pts = keep;
        ol->pts = m->pool + (size_t)last * (size_t)m->cfg.max_points;
    }
    m->obs[last].n_pts = 0;
    m->obs[last].keep_every = 1;
    m->obs[last].offered = 0;
    m->n--;
}

int sn_map_add_scan(sn_map *m, const sn_scan *s)
{
    int np = sn_scan_points(s, m->scan_pts, m->scan_beam, SN_SCAN_MAX);
    int nc = sn_cluster_points(&m->cfg, m->scan_pts, m->scan_beam, np, m->scan_cl, SN_SCAN_MAX);
    for (int k = 0; k < nc; k++) {
        const sn_cluster *cl = &m->scan_cl[k];
        const sn_point *p = m->scan_pts + cl->first;
        int target = -1;
        for (int j = 0; j < m->n; j++) {
            sn_obstacle *o = &m->obs[j];
            double lim = o->r + m->cfg.merge_gap;
            int touch = 0;
            for (int i = 0; i < cl->count && !touch; i++)
                touch = hypot(p[i].x - o->cx, p[i].y - o->cy) <= lim;
            if (!touch)
                continue;
            if (target < 0) {
                target = j;
            } else {
                /* the cluster bridges two obstacles: they are one */
                fuse(m, target, j);
                if (target == m->n) /* target was the last and moved into slot j */
                    target = j;
                j--; /* slot j now holds another obstacle */
            }
        }
        if (target < 0) {
            if (m->n == m->cfg.max_obstacles) {
                m->dropped++;
                continue;
            }
            target = m->n++;
            sn_obstacle *o = &m->obs[target];
            sn_lsq_init(&o->lsq, p[0].x, p[0].y);
            o->hits = 0;
            o->n_pts = 0;
            o->keep_every = 1;
            o->offered = 0;
            o->t_first = s->t;
        }
        sn_obstacle *o = &m->obs[target];
        for (int i = 0; i < cl->count; i++) {
            sn_lsq_add(&o->lsq, p[i].x, p[i].y);
            store_point(m, o, p[i]);
        }
        o->hits += cl->count;
        refit(m, o);
    }
    return nc;
}
