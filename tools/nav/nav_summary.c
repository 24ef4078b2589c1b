/* nav_summary.c: navigation's part of summary.json (docs/logs.md, nav.*). */
#include "nav_summary.h"

#include <math.h>

static json_t *num_or_null(double x) { return isfinite(x) ? json_real(x) : json_null(); }

json_t *nt_scn_nav_json(const sn_nav *nav, const sp_circle *obs, int n_obs)
{
    const sn_config *c = sn_nav_config(nav);
    const sn_decision *d = sn_nav_decision(nav);
    const sn_map *m = sn_nav_map(nav);
    int ng;
    const sn_gauss *g = sn_nav_gaussians(nav, &ng);
    json_t *o = json_object(), *a;

    a = json_array();
    for (int i = 0; i < c->n_waypoints; i++)
        json_array_append_new(a, json_pack("[ff]", c->waypoints[i][0], c->waypoints[i][1]));
    json_object_set_new(o, "waypoints", a);
    json_object_set_new(o, "proximity", json_real(c->proximity));
    a = json_array();
    for (int i = 0; i < n_obs; i++) {
        const sp_circle *t = &obs[i];
        json_array_append_new(a, json_pack("[fff]", t->x, t->y, t->r));
    }
    json_object_set_new(o, "obstacles_true", a);
    a = json_array();
    for (int i = 0; i < m->n; i++)
        json_array_append_new(a, json_pack("[fff]", m->obs[i].cx, m->obs[i].cy, m->obs[i].r));
    json_object_set_new(o, "obstacles_est", a);
    json_t *p = json_object(), *ga = json_array();
    json_object_set_new(p, "threshold", json_real(c->fr));
    json_object_set_new(p, "margin", json_real(c->margin));
    for (int i = 0; i < ng; i++)
        json_array_append_new(ga, json_pack("[fff]", g[i].x, g[i].y, g[i].sigma));
    json_object_set_new(p, "gaussians", ga);
    json_object_set_new(o, "ptem", p);
    a = json_array();
    for (int i = 0; i < SN_N_STATES; i++)
        json_array_append_new(a, json_string(sn_state_name(i)));
    json_object_set_new(o, "states", a);
    a = json_array();
    for (int i = 0; i < d->n_transitions; i++)
        json_array_append_new(a, json_pack("[fii]", d->transitions[i].t, d->transitions[i].from,
                                           d->transitions[i].to));
    json_object_set_new(o, "transitions", a);
    json_object_set_new(o, "transitions_lost", json_integer(d->transitions_lost));
    a = json_array();
    for (int i = 0; i < c->n_waypoints; i++)
        json_array_append_new(a, num_or_null(d->waypoint_times[i]));
    json_object_set_new(o, "waypoint_times", a);
    json_object_set_new(o, "mission", json_string(d->state == SN_MISSION_COMPLETE ? "complete"
                                                  : d->state == SN_MISSION_FAILED ? "failed"
                                                                                  : "unfinished"));
    json_object_set_new(o, "failure", json_string(sn_failure_str(d->failure)));
    json_object_set_new(o, "time_to_goal", d->state == SN_MISSION_COMPLETE
                                               ? num_or_null(d->waypoint_times[c->n_waypoints - 1])
                                               : json_null());
    /* each true obstacle against the nearest estimate (paper Fig. 13) */
    a = json_array();
    for (int i = 0; i < n_obs; i++) {
        const sp_circle *t = &obs[i];
        int best = -1;
        double bd = INFINITY;
        for (int j = 0; j < m->n; j++) {
            double dd = hypot(m->obs[j].cx - t->x, m->obs[j].cy - t->y);
            if (dd < bd) {
                bd = dd;
                best = j;
            }
        }
        if (best < 0 || bd > t->r + 0.5)
            continue; /* never seen */
        json_array_append_new(a, json_pack("{sisisfsf}", "true", i, "est", best, "centre_error", bd,
                                           "radius_error", m->obs[best].r - t->r));
    }
    json_object_set_new(o, "obstacle_match", a);
    return o;
}


void nt_scn_add_map_history(json_t *o, const nt_hist_history *h)
{
    json_t *a = json_array();
    for (int i = 0; i < h->n_entries; i++) {
        const nt_hist_entry *e = &h->entries[i];
        json_t *cs = json_array();
        for (int j = 0; j < e->n; j++) {
            const nt_hist_cluster *c = &h->clusters[e->first + j];
            json_array_append_new(cs, json_pack("[ffff]", c->x, c->y, c->r, c->sigma));
        }
        json_array_append_new(a, json_pack("[fo]", e->t, cs));
    }
    json_object_set_new(o, "map_history", a);
    json_object_set_new(o, "map_history_dropped", json_integer(h->dropped));
}
