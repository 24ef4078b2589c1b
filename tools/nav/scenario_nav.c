/* scenario_nav.c: parsers of the navigation sections (scenario_nav.h, docs/nav.md). */
#include "scenario_nav.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (3.14159265358979323846 / 180.0)
/* Lateral sway of the body line plus a reserve: the default margin is half the link
 * width plus this (docs/nav.md, "Margin"). */
#define SWAY_AND_RESERVE 0.095

/* ---- waypoints ------------------------------------------------------------------ */

static int parse_point(scn_ctx *c, const json_t *v, const char *path, double out[2])
{
    if (!json_is_array(v) || json_array_size(v) != 2 || !json_is_number(json_array_get(v, 0)) ||
        !json_is_number(json_array_get(v, 1)))
        return scn_fail(c, path, NULL, "must be [x, y] (two numbers, m)");
    for (int k = 0; k < 2; k++) {
        out[k] = json_number_value(json_array_get(v, (size_t)k));
        if (!isfinite(out[k]) || fabs(out[k]) > 1e6)
            return scn_fail(c, path, NULL, "coordinate out of range [-1e6, 1e6]");
    }
    return 0;
}

static int wp_parse(scn_ctx *c, const json_t *v, void **data)
{
    static const char *const keys[] = {"points", "proximity", NULL};
    if (scn_expect_object(c, v, "waypoints") || scn_check_keys(c, v, "waypoints", keys))
        return -1;
    nt_scn_waypoints *w = calloc(1, sizeof *w);
    if (!w)
        return scn_fail(c, "waypoints", NULL, "out of memory");
    *data = w;
    w->proximity = 0.1;
    const json_t *pts = json_object_get(v, "points");
    if (!pts)
        return scn_fail(c, "waypoints", "points", "required (an array of [x, y])");
    if (!json_is_array(pts) || json_array_size(pts) < 1 || json_array_size(pts) > SN_MAX_WAYPOINTS)
        return scn_fail(c, "waypoints", "points", "must be an array of 1..%d [x, y] pairs",
                        SN_MAX_WAYPOINTS);
    w->n = (int)json_array_size(pts);
    for (int i = 0; i < w->n; i++) {
        char path[64];
        snprintf(path, sizeof path, "waypoints.points[%d]", i);
        if (parse_point(c, json_array_get(pts, (size_t)i), path, w->pts[i]))
            return -1;
    }
    return scn_get_number(c, v, "waypoints", "proximity", 1e-3, 100.0, &w->proximity);
}

static json_t *wp_dump(const void *data)
{
    const nt_scn_waypoints *w = data;
    json_t *o = json_object(), *a = json_array();
    for (int i = 0; i < w->n; i++)
        json_array_append_new(a, json_pack("[ff]", w->pts[i][0], w->pts[i][1]));
    json_object_set_new(o, "points", a);
    json_object_set_new(o, "proximity", json_real(w->proximity));
    return o;
}

const scn_section nt_scn_waypoints_section = {"waypoints", wp_parse, wp_dump, free};

/* ---- obstacles ------------------------------------------------------------------ */

static int parse_circle(scn_ctx *c, const json_t *v, const char *path, sp_circle *out)
{
    static const char *const keys[] = {"x", "y", "r", NULL};
    if (scn_expect_object(c, v, path) || scn_check_keys(c, v, path, keys))
        return -1;
    for (int k = 0; k < 3; k++)
        if (!json_object_get(v, keys[k]))
            return scn_fail(c, path, keys[k], "required");
    out->r = NAN;
    if (scn_get_number(c, v, path, "x", -1e6, 1e6, &out->x) ||
        scn_get_number(c, v, path, "y", -1e6, 1e6, &out->y) ||
        scn_get_number(c, v, path, "r", 0.0, 1e3, &out->r))
        return -1;
    if (!(out->r > 0))
        return scn_fail(c, path, "r", "must be > 0");
    return 0;
}

static int parse_random(scn_ctx *c, const json_t *v, nt_field_params *p)
{
    static const char *const keys[] = {"count", "density", "r_min", "r_max", "x_min", "x_max",
                                       "y_min", "y_max", "clear_start", "clear_waypoints",
                                       "min_gap", "seed", NULL};
    const char *path = "obstacles.random";
    if (scn_expect_object(c, v, path) || scn_check_keys(c, v, path, keys))
        return -1;
    p->count = 0;
    p->density = NAN;
    p->r_min = 0.05;
    p->r_max = 0.1;
    p->box[0] = p->box[1] = p->box[2] = p->box[3] = NAN;
    p->clear_start = 0.3;
    p->clear_waypoints = 0.3;
    p->min_gap = 0.0;
    int seed = 1;
    if (scn_get_int(c, v, path, "count", 0, NVS_MAX_OBSTACLES, &p->count) ||
        scn_get_number(c, v, path, "density", 0.0, 1e3, &p->density) ||
        scn_get_number(c, v, path, "r_min", 1e-3, 1e3, &p->r_min) ||
        scn_get_number(c, v, path, "r_max", 1e-3, 1e3, &p->r_max) ||
        scn_get_number(c, v, path, "x_min", -1e6, 1e6, &p->box[0]) ||
        scn_get_number(c, v, path, "x_max", -1e6, 1e6, &p->box[1]) ||
        scn_get_number(c, v, path, "y_min", -1e6, 1e6, &p->box[2]) ||
        scn_get_number(c, v, path, "y_max", -1e6, 1e6, &p->box[3]) ||
        scn_get_number(c, v, path, "clear_start", 0.0, 1e3, &p->clear_start) ||
        scn_get_number(c, v, path, "clear_waypoints", 0.0, 1e3, &p->clear_waypoints) ||
        scn_get_number(c, v, path, "min_gap", 0.0, 1e3, &p->min_gap) ||
        scn_get_int(c, v, path, "seed", 0, 2147483647L, &seed))
        return -1;
    p->seed = (uint64_t)seed;
    if (p->count == 0 && isnan(p->density))
        return scn_fail(c, path, "count", "give count or density");
    if (p->count > 0 && !isnan(p->density))
        return scn_fail(c, path, "density", "give count or density, not both");
    if (isnan(p->density))
        p->density = 0.0;
    if (p->r_min > p->r_max)
        return scn_fail(c, path, "r_min", "%.9g is above r_max %.9g", p->r_min, p->r_max);
    static const char *const box[4] = {"x_min", "x_max", "y_min", "y_max"};
    for (int k = 0; k < 4; k++)
        if (isnan(p->box[k]))
            return scn_fail(c, path, box[k], "required (the field's box)");
    if (!(p->box[0] < p->box[1]))
        return scn_fail(c, path, "x_max", "must be above x_min");
    if (!(p->box[2] < p->box[3]))
        return scn_fail(c, path, "y_max", "must be above y_min");
    if (nt_field_wanted(p) > NVS_MAX_OBSTACLES)
        return scn_fail(c, path, "density", "gives more than %d obstacles", NVS_MAX_OBSTACLES);
    return 0;
}

static int obs_parse(scn_ctx *c, const json_t *v, void **data)
{
    nt_scn_obstacles *o = calloc(1, sizeof *o);
    if (!o)
        return scn_fail(c, "obstacles", NULL, "out of memory");
    *data = o;
    const json_t *list = v;
    if (json_is_object(v)) {
        static const char *const keys[] = {"circles", "random", NULL};
        if (scn_check_keys(c, v, "obstacles", keys))
            return -1;
        list = json_object_get(v, "circles");
        const json_t *r = json_object_get(v, "random");
        if (r) {
            o->has_random = 1;
            if (parse_random(c, r, &o->random))
                return -1;
        }
        if (!list)
            return 0;
    }
    if (!json_is_array(list) || json_array_size(list) > NVS_MAX_OBSTACLES)
        return scn_fail(c, "obstacles", json_is_object(v) ? "circles" : NULL,
                        "must be an array of at most %d {x, y, r} (or an object with "
                        "\"circles\" and/or \"random\")", NVS_MAX_OBSTACLES);
    o->n = (int)json_array_size(list);
    for (int i = 0; i < o->n; i++) {
        char path[64];
        snprintf(path, sizeof path, "obstacles%s[%d]", json_is_object(v) ? ".circles" : "", i);
        if (parse_circle(c, json_array_get(list, (size_t)i), path, &o->c[i]))
            return -1;
    }
    return 0;
}

static json_t *obs_dump(const void *data)
{
    const nt_scn_obstacles *o = data;
    json_t *root = json_object(), *a = json_array();
    for (int i = 0; i < o->n; i++)
        json_array_append_new(a, json_pack("{sfsfsf}", "x", o->c[i].x, "y", o->c[i].y, "r", o->c[i].r));
    json_object_set_new(root, "circles", a);
    if (o->has_random) {
        const nt_field_params *p = &o->random;
        json_t *r = json_object();
        if (p->count > 0)
            json_object_set_new(r, "count", json_integer(p->count));
        else
            json_object_set_new(r, "density", json_real(p->density));
        json_object_set_new(r, "r_min", json_real(p->r_min));
        json_object_set_new(r, "r_max", json_real(p->r_max));
        json_object_set_new(r, "x_min", json_real(p->box[0]));
        json_object_set_new(r, "x_max", json_real(p->box[1]));
        json_object_set_new(r, "y_min", json_real(p->box[2]));
        json_object_set_new(r, "y_max", json_real(p->box[3]));
        json_object_set_new(r, "clear_start", json_real(p->clear_start));
        json_object_set_new(r, "clear_waypoints", json_real(p->clear_waypoints));
        json_object_set_new(r, "min_gap", json_real(p->min_gap));
        json_object_set_new(r, "seed", json_integer((json_int_t)p->seed));
        json_object_set_new(root, "random", r);
    }
    return root;
}

const scn_section nt_scn_obstacles_section = {"obstacles", obs_parse, obs_dump, free};

/* ---- sensor --------------------------------------------------------------------- */

static void sensor_defaults(nt_scn_sensor *s)
{
    sp_range_cfg_default(&s->cfg);
    s->rate = 10.0;
}

static int sensor_parse(scn_ctx *c, const json_t *v, void **data)
{
    static const char *const keys[] = {"fov_deg", "resolution_deg", "range", "noise_sd", "seed",
                                       "mount", "rate", NULL};
    if (scn_expect_object(c, v, "sensor") || scn_check_keys(c, v, "sensor", keys))
        return -1;
    nt_scn_sensor *s = calloc(1, sizeof *s);
    if (!s)
        return scn_fail(c, "sensor", NULL, "out of memory");
    *data = s;
    sensor_defaults(s);
    double fov = s->cfg.fov / DEG, res = s->cfg.resolution / DEG;
    int seed = (int)s->cfg.seed;
    if (scn_get_number(c, v, "sensor", "fov_deg", 1e-3, 360.0, &fov) ||
        scn_get_number(c, v, "sensor", "resolution_deg", 1e-3, 360.0, &res) ||
        scn_get_number(c, v, "sensor", "range", 1e-3, 1e3, &s->cfg.range_max) ||
        scn_get_number(c, v, "sensor", "noise_sd", 0.0, 10.0, &s->cfg.noise_sd) ||
        scn_get_int(c, v, "sensor", "seed", 0, 2147483647L, &seed) ||
        scn_get_number(c, v, "sensor", "mount", -100.0, 100.0, &s->cfg.mount) ||
        scn_get_number(c, v, "sensor", "rate", 1e-3, 1e4, &s->rate))
        return -1;
    s->cfg.fov = fov * DEG;
    s->cfg.resolution = res * DEG;
    s->cfg.seed = (uint64_t)seed;
    if (res > fov)
        return scn_fail(c, "sensor", "resolution_deg", "%.9g is above fov_deg %.9g", res, fov);
    double q = fov / res;
    if ((fov >= 360.0 ? floor(q + 1e-9) : floor(q + 1e-9) + 1) > SP_RANGE_MAX_BEAMS)
        return scn_fail(c, "sensor", "resolution_deg", "gives more than %d beams over fov_deg",
                        SP_RANGE_MAX_BEAMS);
    const scn_scenario *sc = scn_ctx_scenario(c);
    if (s->rate > 1.0 / sc->timing.control_period * (1 + 1e-9))
        return scn_fail(c, "sensor", "rate", "%.9g Hz is above the control rate %.9g Hz", s->rate,
                        1.0 / sc->timing.control_period);
    return 0;
}

static json_t *sensor_dump(const void *data)
{
    const nt_scn_sensor *s = data;
    json_t *o = json_object();
    json_object_set_new(o, "fov_deg", json_real(s->cfg.fov / DEG));
    json_object_set_new(o, "resolution_deg", json_real(s->cfg.resolution / DEG));
    json_object_set_new(o, "range", json_real(s->cfg.range_max));
    json_object_set_new(o, "noise_sd", json_real(s->cfg.noise_sd));
    json_object_set_new(o, "seed", json_integer((json_int_t)s->cfg.seed));
    /* Not given: the head link's front end, whatever its length; left out so that the
     * settings load back to the same (a null would not). */
    if (!isnan(s->cfg.mount)) json_object_set_new(o, "mount", json_real(s->cfg.mount));
    json_object_set_new(o, "rate", json_real(s->rate));
    return o;
}

const scn_section nt_scn_sensor_section = {"sensor", sensor_parse, sensor_dump, free};

/* ---- nav ------------------------------------------------------------------------ */

static void nav_defaults(nt_scn_nav *n, const scn_scenario *sc)
{
    sn_nav_config_default(&n->cfg);
    n->cfg.margin = 0.5 * sc->robot.link_width + SWAY_AND_RESERVE;
    /* steer a point a quarter body length ahead of the centre of mass (docs/nav.md) */
    n->cfg.ref_ahead = 0.25 * sc->robot.links * sc->robot.link_length;
    n->rate = 10.0;
}

static const char *const fit_names[] = {"centroid", "circle", NULL};

static int nav_parse(scn_ctx *c, const json_t *v, void **data)
{
    static const char *const keys[] = {
        "rate", "max_speed", "threshold", "margin", "lead_time", "slack", "mission_timeout",
        "wait_timeout", "cluster_gap", "min_points", "merge_gap", "fit", "offset_max",
        "bend_extra", "v_min_frac", "turn_slow_deg", "v_turn_frac", "dwell", "ref_ahead",
        "aim_hold", "pass_tol", "pass_near", "los_near", NULL};
    if (scn_expect_object(c, v, "nav") || scn_check_keys(c, v, "nav", keys))
        return -1;
    nt_scn_nav *n = calloc(1, sizeof *n);
    if (!n)
        return scn_fail(c, "nav", NULL, "out of memory");
    *data = n;
    const scn_scenario *sc = scn_ctx_scenario(c);
    nav_defaults(n, sc);
    sn_config *k = &n->cfg;
    int fit = (int)k->map.fit;
    double turn_deg = k->guide.turn_slow / DEG;
    if (scn_get_number(c, v, "nav", "rate", 1e-3, 1e4, &n->rate) ||
        scn_get_number(c, v, "nav", "max_speed", 1e-4, 10.0, &k->v_max) ||
        scn_get_number(c, v, "nav", "threshold", 1e-9, 1e9, &k->fr) ||
        scn_get_number(c, v, "nav", "margin", 0.0, 100.0, &k->margin) ||
        scn_get_number(c, v, "nav", "lead_time", 1e-3, 1e4, &k->guide.lead_time) ||
        scn_get_number(c, v, "nav", "slack", 1e-3, 1e3, &k->guide.slack) ||
        scn_get_number(c, v, "nav", "mission_timeout", 1e-3, 1e7, &k->mission_timeout) ||
        scn_get_number(c, v, "nav", "wait_timeout", 1e-3, 1e7, &k->wait_timeout) ||
        scn_get_number(c, v, "nav", "cluster_gap", 1e-4, 100.0, &k->map.gap) ||
        scn_get_int(c, v, "nav", "min_points", 1, 1000, &k->map.min_points) ||
        scn_get_number(c, v, "nav", "merge_gap", 0.0, 100.0, &k->map.merge_gap) ||
        scn_get_enum(c, v, "nav", "fit", fit_names, &fit) ||
        scn_get_number(c, v, "nav", "offset_max", 1e-3, 100.0, &k->guide.offset_max) ||
        scn_get_number(c, v, "nav", "bend_extra", 0.0, 100.0, &k->guide.bend_extra) ||
        scn_get_number(c, v, "nav", "v_min_frac", 0.0, 1.0, &k->guide.v_min_frac) ||
        scn_get_number(c, v, "nav", "turn_slow_deg", 0.0, 360.0, &turn_deg) ||
        scn_get_number(c, v, "nav", "v_turn_frac", 0.0, 1.0, &k->guide.v_turn_frac) ||
        scn_get_number(c, v, "nav", "dwell", 0.0, 1e3, &k->dwell) ||
        scn_get_number(c, v, "nav", "ref_ahead", -100.0, 100.0, &k->ref_ahead) ||
        scn_get_number(c, v, "nav", "aim_hold", 0.0, 100.0, &k->guide.aim_hold) ||
        scn_get_number(c, v, "nav", "pass_tol", 0.0, 100.0, &k->guide.pass_tol) ||
        scn_get_number(c, v, "nav", "pass_near", 0.0, 100.0, &k->guide.pass_near) ||
        scn_get_number(c, v, "nav", "los_near", 0.0, 100.0, &k->guide.los_near))
        return -1;
    k->guide.turn_slow = turn_deg * DEG;
    k->map.fit = (sn_fit)fit;
    if (n->rate > 1.0 / sc->timing.control_period * (1 + 1e-9))
        return scn_fail(c, "nav", "rate", "%.9g Hz is above the control rate %.9g Hz", n->rate,
                        1.0 / sc->timing.control_period);
    return 0;
}

static json_t *nav_dump(const void *data)
{
    const nt_scn_nav *n = data;
    const sn_config *k = &n->cfg;
    json_t *o = json_object();
    json_object_set_new(o, "rate", json_real(n->rate));
    json_object_set_new(o, "max_speed", json_real(k->v_max));
    json_object_set_new(o, "threshold", json_real(k->fr));
    json_object_set_new(o, "margin", json_real(k->margin));
    json_object_set_new(o, "lead_time", json_real(k->guide.lead_time));
    json_object_set_new(o, "slack", json_real(k->guide.slack));
    json_object_set_new(o, "mission_timeout", json_real(k->mission_timeout));
    json_object_set_new(o, "wait_timeout", json_real(k->wait_timeout));
    json_object_set_new(o, "cluster_gap", json_real(k->map.gap));
    json_object_set_new(o, "min_points", json_integer(k->map.min_points));
    json_object_set_new(o, "merge_gap", json_real(k->map.merge_gap));
    json_object_set_new(o, "fit", json_string(fit_names[k->map.fit]));
    json_object_set_new(o, "offset_max", json_real(k->guide.offset_max));
    json_object_set_new(o, "bend_extra", json_real(k->guide.bend_extra));
    json_object_set_new(o, "v_min_frac", json_real(k->guide.v_min_frac));
    json_object_set_new(o, "turn_slow_deg", json_real(k->guide.turn_slow / DEG));
    json_object_set_new(o, "v_turn_frac", json_real(k->guide.v_turn_frac));
    json_object_set_new(o, "dwell", json_real(k->dwell));
    json_object_set_new(o, "ref_ahead", json_real(k->ref_ahead));
    json_object_set_new(o, "aim_hold", json_real(k->guide.aim_hold));
    json_object_set_new(o, "pass_tol", json_real(k->guide.pass_tol));
    json_object_set_new(o, "pass_near", json_real(k->guide.pass_near));
    json_object_set_new(o, "los_near", json_real(k->guide.los_near));
    return o;
}

const scn_section nt_scn_nav_section = {"nav", nav_parse, nav_dump, free};

/* ---- the whole setup ------------------------------------------------------------ */

int nt_scn_present(const scn_scenario *s)
{
    return scn_ext_data(s, "waypoints") || scn_ext_data(s, "nav") || scn_ext_data(s, "sensor") ||
           scn_ext_data(s, "obstacles");
}

void nt_scn_start_segment(const scn_scenario *s, double seg[4])
{
    double len = s->robot.links * s->robot.link_length;
    seg[0] = s->initial.x;
    seg[1] = s->initial.y;
    seg[2] = s->initial.x + len * cos(s->initial.heading);
    seg[3] = s->initial.y + len * sin(s->initial.heading);
}

int nt_scn_build(const scn_scenario *s, nt_scn_setup *out, char *err, size_t errlen)
{
    const nt_scn_waypoints *w = scn_ext_data(s, "waypoints");
    const nt_scn_nav *n = scn_ext_data(s, "nav");
    const nt_scn_sensor *se = scn_ext_data(s, "sensor");
    const nt_scn_obstacles *o = scn_ext_data(s, "obstacles");
    const char *f = s->path ? s->path : "<scenario>";
    if (!w) {
        snprintf(err, errlen, "%s: waypoints: required when %s is given", f,
                 n ? "nav" : (se ? "sensor" : "obstacles"));
        return -1;
    }
    memset(out, 0, sizeof *out);
    if (n) {
        out->nav = n->cfg;
        out->nav_rate = n->rate;
    } else {
        nt_scn_nav d;
        nav_defaults(&d, s);
        out->nav = d.cfg;
        out->nav_rate = d.rate;
    }
    out->nav.n_waypoints = w->n;
    memcpy(out->nav.waypoints, w->pts, sizeof w->pts);
    out->nav.proximity = w->proximity;
    if (se) {
        out->sensor = se->cfg;
        out->sensor_rate = se->rate;
    } else {
        nt_scn_sensor d;
        sensor_defaults(&d);
        out->sensor = d.cfg;
        out->sensor_rate = d.rate;
    }
    if (o) {
        memcpy(out->obs, o->c, (size_t)o->n * sizeof o->c[0]);
        out->n_obs = o->n;
        if (o->has_random) {
            double seg[4];
            nt_scn_start_segment(s, seg);
            out->n_obs += nt_field_generate(&o->random, seg, (const double(*)[2])w->pts, w->n,
                                       out->obs + out->n_obs, NVS_MAX_OBSTACLES);
        }
    }
    char e2[160];
    sn_nav *probe = sn_nav_new(&out->nav, e2, sizeof e2);
    if (!probe) {
        snprintf(err, errlen, "%s: nav: %s", f, e2);
        return -1;
    }
    sn_nav_free(probe);
    return 0;
}

const scn_section *const nt_scn_sections[] = {
    &nt_scn_waypoints_section, &nt_scn_obstacles_section, &nt_scn_sensor_section, &nt_scn_nav_section,
};
const int nt_scn_n_sections = (int)(sizeof nt_scn_sections / sizeof nt_scn_sections[0]);
