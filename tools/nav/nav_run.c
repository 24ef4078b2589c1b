/* nav_run.c: navigation as snake-run's command source (nav_run.h). */
#include "nav_run.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "nav_summary.h"
#include "snakeplant/range_sensor.h"

struct nt_run_state {
    nt_scn_setup setup;
    sn_nav *nav;
    sp_range_sensor sensor;
    sn_scan scan;
    long scan_every, nav_every;   /* in control periods                    */
    sn_cmd last;                  /* last navigation command               */
    int have_cmd;
    double min_clearance, min_clearance_t;
    int min_link, min_obs;
    long collision_periods;
    double first_collision_t;
    double path_length, last_com[2];
    int have_com;
    double t_now;
    double ranges[SP_RANGE_MAX_BEAMS];
    nt_hist_history hist;             /* the map as it grew (map_history.h) */
};

static const char *const col_names[] = {"target_x", "target_y", "nav_state", "waypoint"};

static long every(double rate, double tc)
{
    long k = lround(1.0 / (rate * tc));
    return k < 1 ? 1 : k;
}

/* The pose motion capture reports: centre of mass and mean absolute link angle. */
static void plant_pose(const run_loop *L, sn_pose *p)
{
    const double *com = L->sens.com; /* sk_com of this state, from run_sense */
    double hb = 0.0;
    for (int i = 0; i < L->model->n; i++)
        hb += L->data->q[2 + i];
    p->t = L->data->t;
    p->x = com[0];
    p->y = com[1];
    p->heading = hb / L->model->n;
}

static int command(void *self, const run_loop *L, double *heading_cmd, double *speed_cmd,
                   char *err, size_t errlen)
{
    (void)err;
    (void)errlen;
    nt_run_state *st = self;
    long k = L->period;
    st->t_now = L->data->t;

    /* judge the body against the true obstacles, every period */
    int link, ob;
    /* only a clearance below the minimum so far, or below 0 (a collision), changes anything */
    const double limit = st->min_clearance > 0.0 ? st->min_clearance : 0.0;
    double cl = sp_body_clearance_below(L->model, L->data, st->setup.obs, st->setup.n_obs, limit,
                                        &link, &ob);
    if (cl < st->min_clearance) {
        st->min_clearance = cl;
        st->min_clearance_t = L->data->t;
        st->min_link = link;
        st->min_obs = ob;
    }
    if (cl < 0.0) {
        if (st->collision_periods == 0)
            st->first_collision_t = L->data->t;
        st->collision_periods++;
    }
    sn_pose pose;
    plant_pose(L, &pose);
    if (st->have_com)
        st->path_length += hypot(pose.x - st->last_com[0], pose.y - st->last_com[1]);
    st->last_com[0] = pose.x;
    st->last_com[1] = pose.y;
    st->have_com = 1;

    /* the range sensor, at its rate; values cross as the LCM range_scan_t carries them */
    if (k % st->scan_every == 0) {
        double sp[3];
        int n = sp_range_scan(&st->sensor, L->model, L->data, st->setup.obs, st->setup.n_obs, sp,
                              st->ranges);
        sn_scan *s = &st->scan;
        s->t = L->data->t;
        s->x = sp[0];
        s->y = sp[1];
        s->theta = sp[2];
        s->angle_min = (float)st->sensor.angle_min;
        s->angle_inc = (float)st->sensor.cfg.resolution;
        s->range_max = (float)st->sensor.cfg.range_max;
        s->n = n;
        for (int i = 0; i < n; i++)
            s->ranges[i] = (float)st->ranges[i];
        sn_nav_scan(st->nav, s);
        nt_hist_record(&st->hist, s->t, st->nav);
    }
    /* navigation, at its rate; commands held in between (nav_cmd_t carries floats) */
    if (k % st->nav_every == 0 || !st->have_cmd) {
        sn_nav_step(st->nav, &pose, &st->last);
        st->last.heading = (float)st->last.heading;
        st->last.speed = (float)st->last.speed;
        st->have_cmd = 1;
    }
    *heading_cmd = st->last.heading;
    *speed_cmd = st->last.speed;
    return sn_nav_done(st->nav) ? 1 : 0;
}

static void cols(void *self, double *vals)
{
    const nt_run_state *st = self;
    vals[0] = st->last.target[0];
    vals[1] = st->last.target[1];
    vals[2] = st->last.state;
    vals[3] = st->last.waypoint;
}

static json_t *summary(void *self)
{
    nt_run_state *st = self;
    json_t *o = nt_scn_nav_json(st->nav, st->setup.obs, st->setup.n_obs);
    nt_hist_finish(&st->hist, st->nav);
    nt_scn_add_map_history(o, &st->hist);
    json_object_set_new(o, "path_length", json_real(st->path_length));
    json_object_set_new(o, "min_clearance", isfinite(st->min_clearance) ? json_real(st->min_clearance) : json_null());
    json_object_set_new(o, "min_clearance_t", isfinite(st->min_clearance_t) ? json_real(st->min_clearance_t) : json_null());
    json_object_set_new(o, "min_clearance_link", json_integer(st->min_link + 1));
    json_object_set_new(o, "collision_periods", json_integer(st->collision_periods));
    return o;
}

int nt_run_open(const scn_scenario *s, run_commander *cmd, char *err, size_t errlen)
{
    nt_run_state *st = calloc(1, sizeof *st);
    if (!st) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    if (nt_scn_build(s, &st->setup, err, errlen)) {
        free(st);
        return -1;
    }
    char e2[160];
    if (sp_range_init(&st->sensor, &st->setup.sensor, e2, sizeof e2)) {
        snprintf(err, errlen, "%s: %s", s->path ? s->path : "<scenario>", e2);
        free(st);
        return -1;
    }
    st->nav = sn_nav_new(&st->setup.nav, e2, sizeof e2);
    if (!st->nav) {
        snprintf(err, errlen, "%s: nav: %s", s->path ? s->path : "<scenario>", e2);
        free(st);
        return -1;
    }
    double tc = s->timing.control_period;
    st->scan_every = every(st->setup.sensor_rate, tc);
    st->nav_every = every(st->setup.nav_rate, tc);
    st->min_clearance = INFINITY;
    st->min_clearance_t = NAN;
    st->min_link = -1;
    st->min_obs = -1;
    nt_hist_init(&st->hist);
    memset(cmd, 0, sizeof *cmd);
    cmd->name = "nav";
    cmd->self = st;
    cmd->command = command;
    cmd->n_cols = 4;
    cmd->col_names = col_names;
    cmd->cols = cols;
    cmd->summary = summary;
    cmd->summary_key = "nav";
    return 0;
}

void nt_run_close(run_commander *cmd)
{
    nt_run_state *st = cmd->self;
    if (!st)
        return;
    sn_nav_free(st->nav);
    free(st);
    cmd->self = NULL;
}

void nt_run_result_get(const run_commander *cmd, nt_run_result *r)
{
    const nt_run_state *st = cmd->self;
    const sn_decision *d = sn_nav_decision(st->nav);
    const sn_config *c = sn_nav_config(st->nav);
    r->complete = d->state == SN_MISSION_COMPLETE;
    r->failed = d->state == SN_MISSION_FAILED;
    r->failure = d->failure;
    r->time_to_goal = r->complete ? d->waypoint_times[c->n_waypoints - 1] : NAN;
    r->min_clearance = st->min_clearance;
    r->collision_periods = st->collision_periods;
    r->path_length = st->path_length;
    r->n_obstacles = st->setup.n_obs;
}
