/* nav_proc.c: snake-nav's message handling (nav_proc.h). */
#include "nav_proc.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include <jansson.h>

#include "snakenav/decision.h"

int nt_proc_load_state(const char *path, const char *scenario, char *err, size_t errlen)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        if (errno == ENOENT) return 0;
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    json_error_t je;
    json_t *j = json_loadf(f, 0, &je);
    fclose(f);
    json_t *sc = j ? json_object_get(j, "scenario") : NULL, *wp = j ? json_object_get(j, "waypoint") : NULL;
    int k = -1;
    if (!j || !json_is_string(sc) || !json_is_integer(wp) || json_integer_value(wp) < 0 ||
        json_integer_value(wp) > 10000)
        snprintf(err, errlen, "%s: not a mission state (want {\"scenario\": PATH, \"waypoint\": K})", path);
    else if (strcmp(json_string_value(sc), scenario) != 0)
        snprintf(err, errlen, "%s: the state of %s, not of %s", path, json_string_value(sc), scenario);
    else
        k = (int)json_integer_value(wp);
    json_decref(j);
    return k;
}

/* The mission's progress to the state file, whole, when the waypoint changed. */
static void save_state(nt_proc_state *p, int waypoint)
{
    if (!p->state_path || waypoint == p->wp_saved) return;
    char tmp[4300];
    snprintf(tmp, sizeof tmp, "%s.tmp", p->state_path);
    json_t *j = json_pack("{ss si}", "scenario", p->scenario ? p->scenario : "", "waypoint", waypoint);
    if (j && json_dump_file(j, tmp, 0) == 0 && rename(tmp, p->state_path) == 0)
        p->wp_saved = waypoint;
    else
        remove(tmp);
    json_decref(j);
}

/* Answers the waiting pose: a navigation step at navigation periods, then the command. */
static void answer(nt_proc_state *p)
{
    if (!p->have_pose)
        return;
    p->have_pose = 0;
    if (!p->done && (p->pose_step % p->nav_every == 0 || !p->have_cmd)) {
        sn_nav_step(p->nav, &p->pose, &p->cmd);
        /* the command crosses as float, as in the one-process run */
        p->cmd.heading = (float)p->cmd.heading;
        p->cmd.speed = (float)p->cmd.speed;
        p->have_cmd = 1;
    }
    snake_nav_cmd_t m = {
        .step = p->pose_step,
        .t = p->pose.t,
        .heading = (float)p->cmd.heading,
        .speed = (float)p->cmd.speed,
        .flags = 0,
        /* for the plant's log (snake-sim writes the navigation columns from these) */
        .target = {p->cmd.target[0], p->cmd.target[1]},
        .state = (int16_t)p->cmd.state,
        .waypoint = (int16_t)(p->cmd.waypoint + p->wp_offset),
    };
    int over = sn_nav_done(p->nav);
    if (over)
        m.flags = 2; /* stop: the mission is over (complete or failed) */
    snake_nav_cmd_t_publish(p->lcm, NVP_CH_CMD, &m);
    p->cmds++;
    p->last_msg = m;
    p->answered_step = p->pose_step;
    if (p->log)
        fprintf(p->log, "%ld,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d\n", p->pose_step, p->pose.t,
                p->cmd.heading, p->cmd.speed, p->cmd.target[0], p->cmd.target[1], p->cmd.state,
                p->cmd.waypoint + p->wp_offset);
    save_state(p, p->cmd.waypoint + p->wp_offset);
    if (over)
        p->done = 1;
}

static int scan_due(const nt_proc_state *p, long step)
{
    return step % p->scan_every == 0 && p->last_scan_step < step;
}

/* A restarted process (no command sent yet) and a plant past step 0: the plant has taken
 * commands, so the mission state comes before its next repeat; wait for it. */
static int awaiting_state(const nt_proc_state *p, long step)
{
    return p->resume && p->cmds == 0 && !p->heard_state && step > 0;
}

void nt_proc_on_pose(nt_proc_state *p, const snake_pose_t *m)
{
    p->poses++;
    long step = (long)m->step;
    if (awaiting_state(p, step)) {
        p->unanswered++;
        return;
    }
    /* a plant that has not heard our answer publishes its pose again: answer again, the same */
    if (p->cmds > 0 && step == p->answered_step) {
        snake_nav_cmd_t_publish(p->lcm, NVP_CH_CMD, &p->last_msg);
        p->repeats++;
        return;
    }
    if ((p->cmds > 0 && step < p->answered_step) || (p->have_pose && step == p->pose_step)) {
        p->repeats++; /* an old pose, or the waiting one again */
        return;
    }
    if (p->have_pose)
        answer(p); /* a newer pose: the older one's scan is not coming */
    p->pose.t = m->t;
    p->pose.x = m->com[0];
    p->pose.y = m->com[1];
    p->pose.heading = m->heading;
    p->pose_step = (long)m->step;
    p->have_pose = 1;
    if (!scan_due(p, p->pose_step))
        answer(p);
}

void nt_proc_on_scan(nt_proc_state *p, const snake_range_scan_t *m)
{
    p->scans++;
    long step = (long)m->step;
    if (awaiting_state(p, step)) {
        p->unanswered++; /* it comes again after the state, with its pose */
        return;
    }
    if (step == p->last_scan_step) {
        p->repeats++; /* the same scan again (the plant repeats while it waits) */
        return;
    }
    if (step < p->last_scan_step || (p->cmds > 0 && !p->have_pose && step <= p->pose_step)) {
        p->late_scans++; /* its period was answered already */
        return;
    }
    sn_scan s;
    s.t = m->t;
    s.x = m->origin[0];
    s.y = m->origin[1];
    s.theta = m->origin[2];
    s.angle_min = m->angle_min;
    s.angle_inc = m->angle_step;
    s.range_max = m->range_max;
    s.n = m->n < SN_SCAN_MAX ? m->n : SN_SCAN_MAX;
    for (int i = 0; i < s.n; i++)
        s.ranges[i] = m->ranges[i];
    if (p->have_pose && step > p->pose_step)
        answer(p); /* a scan of a later period: the waiting pose's scan is not coming */
    sn_nav_scan(p->nav, &s);
    if (p->hist)
        nt_hist_record(p->hist, s.t, p->nav);
    p->last_scan_step = step;
    if (p->have_pose && step == p->pose_step)
        answer(p);
}

void nt_proc_on_state(nt_proc_state *p, const snake_nav_cmd_t *m)
{
    p->plant_states++;
    /* only before our first command: after it, we are the mission state */
    if (p->cmds > 0 || !p->resume || m->waypoint < 0)
        return;
    p->heard_state = 1; /* taken, or refused by resume(): either way, answer from now on */
    if (m->waypoint == p->wp_offset)
        return;
    if (p->resume(p->resume_ctx, m->waypoint) == 0)
        p->resumed_from_plant = m->waypoint;
}

/* The messages that passed snakelcm/lcm_rx.h's checks (finite values, counts within the
 * type's bounds, exact lengths); the rest are counted in rx_pose / rx_scan / rx_state. */
_Static_assert(SNAKE_RX_MAX_BEAMS == SN_SCAN_MAX, "a checked scan fits sn_scan");
static void h_state(const snake_nav_cmd_t *m, void *u)
{
    nt_proc_on_state(u, m);
}

static void h_pose(const snake_pose_t *m, void *u)
{
    nt_proc_on_pose(u, m);
}

static void h_scan(const snake_range_scan_t *m, void *u)
{
    nt_proc_on_scan(u, m);
}

static json_t *reasons_json(const uint64_t *r)
{
    json_t *j = json_object();
    for (int i = 1; i < SNAKE_RX_N_REASONS; i++)
        json_object_set_new(j, snake_rx_reason_name((snake_rx_reason)i), json_integer((json_int_t)r[i]));
    return j;
}

json_t *nt_lcm_rx_json(const snake_rx_counts *const *c, int n)
{
    uint64_t acc = 0, rej = 0, by[SNAKE_RX_N_REASONS] = { 0 };
    json_t *ch = json_object();
    for (int k = 0; k < n; k++) {
        if (!c[k]) continue;
        acc += c[k]->accepted;
        rej += snake_rx_rejected(c[k]);
        for (int i = 1; i < SNAKE_RX_N_REASONS; i++) by[i] += c[k]->rejected[i];
        json_object_set_new(ch, c[k]->channel ? c[k]->channel : "?",
                            json_pack("{sI sI so}", "accepted", (json_int_t)c[k]->accepted, "rejected",
                                      (json_int_t)snake_rx_rejected(c[k]), "reasons",
                                      reasons_json(c[k]->rejected)));
    }
    return json_pack("{sI sI so so}", "accepted", (json_int_t)acc, "rejected", (json_int_t)rej,
                     "reasons", reasons_json(by), "channels", ch);
}

int nt_proc_open(nt_proc_state *p, lcm_t *lcm, sn_nav *nav, long nav_every, long scan_every, FILE *log)
{
    memset(p, 0, sizeof *p);
    p->lcm = lcm;
    p->nav = nav;
    p->nav_every = nav_every < 1 ? 1 : nav_every;
    p->scan_every = scan_every < 1 ? 1 : scan_every;
    p->last_scan_step = -1;
    p->pose_step = -1;
    p->wp_saved = -1;
    p->answered_step = -1;
    p->resumed_from_plant = -1;
    p->log = log;
    if (log)
        fputs("step,t,heading_cmd,speed_cmd,target_x,target_y,nav_state,waypoint\n", log);
    p->sub_pose = snake_rx_subscribe_pose(lcm, NVP_CH_POSE, h_pose, p, &p->rx_pose, "snake-nav");
    p->sub_scan = snake_rx_subscribe_range_scan(lcm, NVP_CH_SCAN, h_scan, p, &p->rx_scan, "snake-nav");
    /* the plant's mission state is a navigation command: NAV_CMD's ranges, a decision
     * state, a waypoint of a mission (resume() refuses one beyond this scenario's) */
    const snake_rx_nav_limits lim = { 32.0f, 1.0f, 3, SN_N_STATES, SN_MAX_WAYPOINTS };
    p->sub_state = snake_rx_subscribe_nav_cmd(lcm, NVP_CH_STATE, &lim, h_state, p, &p->rx_state, "snake-nav");
    return p->sub_pose && p->sub_scan && p->sub_state ? 0 : -1;
}

void nt_proc_close(nt_proc_state *p)
{
    snake_rx_unsubscribe(p->lcm, p->sub_pose);
    snake_rx_unsubscribe(p->lcm, p->sub_scan);
    snake_rx_unsubscribe(p->lcm, p->sub_state);
    p->sub_state = NULL;
    p->sub_pose = NULL;
    p->sub_scan = NULL;
}
