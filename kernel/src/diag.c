/* diag.c: diagnostics (energy, momenta, centre of mass, link centre poses). */
#include <math.h>
#include <string.h>

#include "kernel_internal.h"

typedef struct {
    double x, y, th, vx, vy, w; /* centre position, angle; centre velocity, rate */
} centre;

/* The link centre states of d's q and qd, kept in the workspace and recomputed only when
 * q, qd or a half length changed (compared bit for bit): the diagnostics are called several
 * times per state.  Tail to head, from the rear joint point of each link and its velocity;
 * cos and sin by libm (kept too). */
static const double *diag_centres(const sk_model *m, const sk_data *d)
{
    sk_workspace *ws = d->ws;
    const int n = m->n, nq = n + 2;
    double *key = ws->diag_key, *cs = ws->diag_cs;
    const size_t qb = (size_t)nq * sizeof(double), lb = (size_t)n * sizeof(double);
    if (ws->diag_valid && memcmp(key, d->q, qb) == 0 && memcmp(key + nq, d->qd, qb) == 0 &&
        memcmp(key + 2 * nq, m->half_len, lb) == 0)
        return cs;
    double jx = d->q[0], jy = d->q[1], jvx = d->qd[0], jvy = d->qd[1];
    for (int i = 0; i < n; i++) {
        const double th = d->q[2 + i], w = d->qd[2 + i];
        const double c = cos(th), s = sin(th), l = m->half_len[i];
        double *r = cs + SK_LINK_STATE * i;
        r[0] = jx + l * c;
        r[1] = jy + l * s;
        r[2] = th;
        r[3] = jvx - w * l * s;
        r[4] = jvy + w * l * c;
        r[5] = w;
        r[6] = c;
        r[7] = s;
        jx += 2.0 * l * c;
        jy += 2.0 * l * s;
        jvx -= 2.0 * w * l * s;
        jvy += 2.0 * w * l * c;
    }
    memcpy(key, d->q, qb);
    memcpy(key + nq, d->qd, qb);
    memcpy(key + 2 * nq, m->half_len, lb);
    ws->diag_valid = 1;
    return cs;
}

const double *sk_link_states(const sk_model *m, const sk_data *d)
{
    return diag_centres(m, d);
}

static centre centre_at(const double *cs, int i)
{
    const double *r = cs + SK_LINK_STATE * i;
    const centre c = {r[0], r[1], r[2], r[3], r[4], r[5]};
    return c;
}

double sk_kinetic_energy(const sk_model *m, const sk_data *d)
{
    double e = 0.0;
    const double *cs = diag_centres(m, d);
    for (int i = 0; i < m->n; i++) {
        const centre c = centre_at(cs, i);
        e += 0.5 * (m->mass[i] * (c.vx * c.vx + c.vy * c.vy) + m->inertia[i] * c.w * c.w);
    }
    return e;
}

void sk_momentum(const sk_model *m, const sk_data *d, double p[2], double *lz)
{
    double px = 0.0, py = 0.0, l = 0.0;
    const double *cs = diag_centres(m, d);
    for (int i = 0; i < m->n; i++) {
        const centre c = centre_at(cs, i);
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
    const double *cs = diag_centres(m, d);
    for (int i = 0; i < m->n; i++) {
        const centre c = centre_at(cs, i);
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
    const centre c = centre_at(diag_centres(m, d), idx);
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
    const double *cs = diag_centres(m, d);
    for (int i = 0; i < m->n; i++) {
        const centre c = centre_at(cs, i);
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
