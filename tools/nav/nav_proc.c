/* nav_proc.c: snake-nav's message handling (nav_proc.h). */
#include "nav_proc.h"

#include <math.h>
#include <string.h>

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
        .waypoint = (int16_t)p->cmd.waypoint,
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
                p->cmd.waypoint);
    if (over)
        p->done = 1;
}

static int scan_due(const nt_proc_state *p, long step)
{
    return step % p->scan_every == 0 && p->last_scan_step < step;
}

void nt_proc_on_pose(nt_proc_state *p, const snake_pose_t *m)
{
    p->poses++;
    long step = (long)m->step;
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

static void h_pose(const lcm_recv_buf_t *rb, const char *ch, const snake_pose_t *m, void *u)
{
    (void)rb;
    (void)ch;
    nt_proc_on_pose(u, m);
}

static void h_scan(const lcm_recv_buf_t *rb, const char *ch, const snake_range_scan_t *m, void *u)
{
    (void)rb;
    (void)ch;
    nt_proc_on_scan(u, m);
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
    p->answered_step = -1;
    p->log = log;
    if (log)
        fputs("step,t,heading_cmd,speed_cmd,target_x,target_y,nav_state,waypoint\n", log);
    p->sub_pose = snake_pose_t_subscribe(lcm, NVP_CH_POSE, h_pose, p);
    p->sub_scan = snake_range_scan_t_subscribe(lcm, NVP_CH_SCAN, h_scan, p);
    return p->sub_pose && p->sub_scan ? 0 : -1;
}

void nt_proc_close(nt_proc_state *p)
{
    if (p->sub_pose)
        snake_pose_t_unsubscribe(p->lcm, p->sub_pose);
    if (p->sub_scan)
        snake_range_scan_t_unsubscribe(p->lcm, p->sub_scan);
    p->sub_pose = NULL;
    p->sub_scan = NULL;
}
