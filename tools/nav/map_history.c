/* map_history.c: the obstacle map as it grew (map_history.h). */
#include "map_history.h"

#include <math.h>
#include <string.h>

void nt_hist_init(nt_hist_history *h)
{
    h->n_entries = 0;
    h->n_clusters = 0;
    h->dropped = 0;
    h->pending = 0;
    h->t_pending = 0.0;
}

/* Largest difference between the map now and the last entry (INFINITY: count differs). */
static double change(const nt_hist_history *h, const sn_nav *nav)
{
    int ng;
    const sn_gauss *g = sn_nav_gaussians(nav, &ng);
    const nt_hist_entry *e = h->n_entries ? &h->entries[h->n_entries - 1] : NULL;
    int n0 = e ? e->n : 0;
    if (ng != n0)
        return INFINITY;
    double d = 0.0;
    for (int i = 0; i < ng; i++) {
        const nt_hist_cluster *c = &h->clusters[e->first + i];
        d = fmax(d, fabs(g[i].x - c->x));
        d = fmax(d, fabs(g[i].y - c->y));
        d = fmax(d, fabs(g[i].r_ca - c->r));
        d = fmax(d, fabs(g[i].sigma - c->sigma));
    }
    return d;
}

static void keep(nt_hist_history *h, double t, const sn_nav *nav)
{
    int ng;
    const sn_gauss *g = sn_nav_gaussians(nav, &ng);
    if (h->n_entries == NVH_MAX_ENTRIES || h->n_clusters + ng > NVH_MAX_CLUSTERS) {
        if (h->n_entries == 0)
            return; /* one map larger than the storage: nothing sensible to keep */
        /* full: the newest state replaces the last entry, so the end stays right */
        h->n_entries--;
        h->n_clusters = h->entries[h->n_entries].first;
        h->dropped++;
        if (h->n_clusters + ng > NVH_MAX_CLUSTERS)
            return;
    }
    nt_hist_entry *e = &h->entries[h->n_entries++];
    e->t = t;
    e->first = h->n_clusters;
    e->n = ng;
    for (int i = 0; i < ng; i++) {
        nt_hist_cluster *c = &h->clusters[h->n_clusters++];
        c->x = g[i].x;
        c->y = g[i].y;
        c->r = g[i].r_ca;
        c->sigma = g[i].sigma;
    }
    h->pending = 0;
}

void nt_hist_record(nt_hist_history *h, double t, const sn_nav *nav)
{
    double d = change(h, nav);
    if (d > NVH_MIN_CHANGE) {
        keep(h, t, nav);
    } else if (d > 0.0) {
        h->pending = 1;
        h->t_pending = t;
    }
}

void nt_hist_finish(nt_hist_history *h, const sn_nav *nav)
{
    if (h->pending && change(h, nav) > 0.0)
        keep(h, h->t_pending, nav);
    h->pending = 0;
}
