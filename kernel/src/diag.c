/* diag.c: diagnostics (energy, momenta, centre of mass, link centre poses). */
#include <math.h>
#include <string.h>

#include "kernel_internal.h"

/* Walks the chain tail to head: the rear joint point of the next link and its velocity. */
typedef struct {
    double jx, jy, jvx, jvy;
    int i;
    const double *c, *s; /* cos, sin of every link angle (diag_trig) */
} walker;

typedef struct {
    double x, y, th, vx, vy, w; /* centre position, angle; centre velocity, rate */
} centre;

/* cos and sin of the link angles of d->q, kept in the workspace and recomputed only when
 * an angle changed (bit for bit): the diagnostics are called several times per state. */
static void diag_trig(const sk_model *m, const sk_data *d, const double **c, const double **s)
{
    sk_workspace *ws = d->ws;
    const size_t bytes = (size_t)m->n * sizeof(double);
    if (!ws->trig_valid || memcmp(ws->trig_q, d->q + 2, bytes) != 0) {
        for (int i = 0; i < m->n; i++) {
            const double th = d->q[2 + i];
            ws->trig_c[i] = cos(th);
            ws->trig_s[i] = sin(th);
        }
        memcpy(ws->trig_q, d->q + 2, bytes);
        ws->trig_valid = 1;
    }
    *c = ws->trig_c;
    *s = ws->trig_s;
}

static walker walk_start(const sk_model *m, const sk_data *d)
{
    walker k = {d->q[0], d->q[1], d->qd[0], d->qd[1], 0, NULL, NULL};
    diag_trig(m, d, &k.c, &k.s);
    return k;
}

/* Centre state of link k->i, then advance to the next link. */
static centre walk_next(const sk_model *m, const sk_data *d, walker *k)
{
    const int i = k->i;
    const double th = d->q[2 + i], w = d->qd[2 + i];
    const double c = k->c[i], s = k->s[i], l = m->half_len[i];
    centre r = {k->jx + l * c, k->jy + l * s, th, k->jvx - w * l * s, k->jvy + w * l * c, w};
    k->jx += 2.0 * l * c;
    k->jy += 2.0 * l * s;
    k->jvx -= 2.0 * w * l * s;
    k->jvy += 2.0 * w * l * c;
    k->i++;
    return r;
}

double sk_kinetic_energy(const sk_model *m, const sk_data *d)
{
    double e = 0.0;
    walker k = walk_start(m, d);
    for (int i = 0; i < m->n; i++) {
        const centre c = walk_next(m, d, &k);
        e += 0.5 * (m->mass[i] * (c.vx * c.vx + c.vy * c.vy) + m->inertia[i] * c.w * c.w);
    }
    return e;
}

void sk_momentum(const sk_model *m, const sk_data *d, double p[2], double *lz)
{
    double px = 0.0, py = 0.0, l = 0.0;
    walker k = walk_start(m, d);
    for (int i = 0; i < m->n; i++) {
        const centre c = walk_next(m, d, &k);
        const double mx = m->mass[i] * c.vx, my = m->mass[i] * c.vy;
        px += mx;
        py += my;
        l += m->inertia[i] * c.w + c.x * my - c.y * mx; /* spin + orbital, about origin */
    }
    if (p) {
        p[0] = px;
        p[1] = py;
    }
    if (lz)
        *lz = l;
}

void sk_com(const sk_model *m, const sk_data *d, double com[2], double comd[2])
{
    double mt = 0.0, x = 0.0, y = 0.0, vx = 0.0, vy = 0.0;
    walker k = walk_start(m, d);
    for (int i = 0; i < m->n; i++) {
        const centre c = walk_next(m, d, &k);
        const double mi = m->mass[i];
        mt += mi;
        x += mi * c.x;
        y += mi * c.y;
        vx += mi * c.vx;
        vy += mi * c.vy;
    }
    if (com) {
        com[0] = x / mt;
        com[1] = y / mt;
    }
    if (comd) {
        comd[0] = vx / mt;
        comd[1] = vy / mt;
    }
}

void sk_link_pose(const sk_model *m, const sk_data *d, int idx, double pose[3], double vel[3])
{
    if (idx < 0 || idx >= m->n)
        return;
    walker k = walk_start(m, d);
    centre c = walk_next(m, d, &k);
    for (int i = 1; i <= idx; i++)
        c = walk_next(m, d, &k);
    if (pose) {
        pose[0] = c.x;
        pose[1] = c.y;
        pose[2] = c.th;
    }
    if (vel) {
        vel[0] = c.vx;
        vel[1] = c.vy;
        vel[2] = c.w;
    }
}

void sk_link_centres(const sk_model *m, const sk_data *d, double *xy, double *vxy)
{
    walker k = walk_start(m, d);
    for (int i = 0; i < m->n; i++) {
        const centre c = walk_next(m, d, &k);
        if (xy) {
            xy[2 * i] = c.x;
            xy[2 * i + 1] = c.y;
        }
        if (vxy) {
            vxy[2 * i] = c.vx;
            vxy[2 * i + 1] = c.vy;
        }
    }
}
