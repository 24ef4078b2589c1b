/* sim_bus.c: snake-sim --bus: the plant with its joint nodes and sensors as a process
 * on a CAN bus (SocketCAN) or LCM, talking to snake-ctrl.
 *
 * The closed loop is snake-run's (tools/run/loop.c) with a link whose controller sits
 * across the bus (the loop's step seam): each period the plant's nodes send their
 * frames (joint states, IMU, body velocity, the scenario's command as NAV_CMD, then
 * SYNC stamped with the step), and the torque, status and telemetry frames that come
 * back are what the plant applies and logs.  So the log.csv is written here, with the
 * controller's internal signals from its telemetry frames (float32 exactly), and it is
 * the same bytes as snake-run's in-process run.  docs/processes.md.
 *   --lockstep  the plant advances step k only when the torque commands, the status with
 *               step echo k and the telemetry of step k have arrived
 *   --realtime  each period starts at a CLOCK_MONOTONIC absolute deadline; the latest
 *               torques are held (zero-order hold); round-trip latency is measured */
#include <errno.h>
#include <math.h>
#include <sys/select.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <jansson.h>

#include "atomic_file.h"
#include "run_logs.h"
#include "budget.h"
#include "bus_link.h"
#include "dirs.h"
#include "lcmtypes/snake_nav_cmd_t.h"
#include "lcmtypes/snake_pose_t.h"
#include "lcmtypes/snake_range_scan_t.h"
#include "lcmtypes/snake_sensors_t.h"
#include "nav_proc.h"
#include "snakelcm/lcm_rx.h"
#include "snakenav/decision.h"
#include "snakeplant/range_sensor.h"
#include "scenario_nav.h"
#include "loop.h"
#include "snakeplant/nodes.h"
#include "snakebus/sb_bus.h"
#include "snakectl/sc_host.h"
#include "snakebus/sb_rt.h"
#include "seams.h"
#include "cli.h"
#include "sim.h"

static const sim_opt bus_opts[] = {
    { "bus", 1 },      { "lockstep", 0 }, { "realtime", 0 },
    { "timeout", 1 },  { "no-commands", 0 }, { "pose", 0 },
    { "typed", 0 },    { "torque-timeout", 1 }, { "faults", 1 }, { "repeat", 1 },
    { "allow-overload", 0 }, { NULL, 0 },
};

typedef struct {
    sb_bus *bus;
    sp_nodes nodes;
    sc_host monitor;  /* decodes our own frames as the controller does: the log's phi */
    bool lockstep, commands, telem_seen;
    double timeout;       /* s of silence before giving up (lockstep)                 */
    int64_t *sent_ns;     /* SYNC send time by step mod 2^16, for the round trip       */
    sb_lat rtt;           /* SYNC k sent -> CTRL_STATUS with step echo k received      */
    long stale;           /* real time: periods without new torque commands            */
    long last_echo;       /* last step echo seen, -1 before                            */
    long periods;
    bool pose, typed;     /* LCM: publish snake.pose_t / snake.sensors_t each period   */
    double wd_timeout_s;  /* the joint nodes' command watchdog, s (0: off)             */
    const run_loop *L;    /* the loop, for the pose (plant truth)                      */
    sw_frame period_tx[SP_NODES_MAX_TX]; /* this period's sensor frames and SYNC       */
    int n_period_tx;
    long repeats;         /* lockstep: periods sent again for a silent controller      */
    int64_t repeat_ns;    /* lockstep: no answer for this long: repeat the period      */
    int64_t last_ctrl_ns; /* when a controller frame was last taken                    */
    char err[512];
} bus_link;

/* Motion capture: the plant's truth as snake.pose_t on SNAKE_POSE (docs/processes.md). */
static void publish_pose(bus_link *b, long period)
{
    lcm_t *lcm = sb_lcm(b->bus);
    const sk_model *m = b->L->model;
    const sk_data *d = b->L->data;
    double com[2], comd[2], hb = 0.0;
    sk_com(m, d, com, comd);
    for (int i = 0; i < m->n; i++) hb += d->q[2 + i];
    double rows[SK_MAX_LINKS > 64 ? 64 : SK_MAX_LINKS][3], *rowp[64];
    int n = m->n < 64 ? m->n : 64;
    for (int i = 0; i < n; i++) {
        double vel[3];
        sk_link_pose(m, d, i, rows[i], vel);
        rowp[i] = rows[i];
    }
    snake_pose_t msg = { .step = period, .t = (double)period * b->L->tc,
                         .com = { com[0], com[1] }, .com_vel = { comd[0], comd[1] },
                         .heading = hb / m->n, .n_links = (int16_t)n, .links = rowp };
    snake_pose_t_publish(lcm, "SNAKE_POSE", &msg);
}

/* The sensor content of the period as the controller decodes it, on SNAKE_SENSORS. */
static void publish_sensors(bus_link *b, long period, const sc_input *in)
{
    float phi[SC_MAX_JOINTS], rate[SC_MAX_JOINTS];
    memcpy(phi, in->phi, sizeof phi);
    memcpy(rate, in->phi_rate, sizeof rate);
    snake_sensors_t msg = { .step = period, .t = (double)period * b->L->tc,
                            .n_joints = (int16_t)b->nodes.n_joints, .phi = phi,
                            .phi_rate = rate, .imu_yaw = in->imu_yaw,
                            .imu_rate = in->imu_rate, .vel = { in->vel[0], in->vel[1] } };
    snake_sensors_t_publish(sb_lcm(b->bus), "SNAKE_SENSORS", &msg);
}

static void note_echo(bus_link *b)
{
    if (!b->nodes.status_seen || b->nodes.status_step == 0xFFFF) return;
    long echo = b->nodes.status_step;
    if (echo == b->last_echo) return;
    b->last_echo = echo;
    sb_lat_add(&b->rtt, sb_now_ns() - b->sent_ns[echo & 0xFFFF]);
}

static int rx_one(bus_link *b, int64_t timeout_us, char *err, size_t errlen)
{
    sw_frame f;
    int r = sb_recv(b->bus, &f, timeout_us);
    if (r < 0) {
        snprintf(err, errlen, "%s", sb_error(b->bus));
        return -1;
    }
    if (r == 1) {
        if (f.id == SW_ID_TELEM) b->telem_seen = true;
        if (sp_nodes_rx(&b->nodes, &f) == SW_OK && f.id >= SW_ID_TORQUE_BASE && f.id < SW_ID_IMU)
            b->last_ctrl_ns = sb_now_ns(); /* a controller frame taken */
        note_echo(b);
    }
    return r;
}

static int to_ctrl(void *self, const run_sensors *s, double hc, double vc, long period,
                   sc_input *in, char *err, size_t errlen)
{
    bus_link *b = self;
    sw_frame f[SP_NODES_MAX_TX];
    int n = sp_nodes_sense(&b->nodes, s->phi, s->phi_rate, s->imu_yaw, s->imu_rate, s->vel, f);
    if (sim_start_request) {
        sim_start_request = 0;
        b->nodes.start_request = true;
    }
    if (b->commands) n += sp_nodes_command(&b->nodes, period, hc, vc, &f[n]);
    sp_nodes_sync(&b->nodes, period, &f[n++]);
    memcpy(b->period_tx, f, (size_t)n * sizeof f[0]);
    b->n_period_tx = n;
    /* nothing that came before we asked is the answer of this step */
    sp_nodes_stage_clear(&b->nodes);
    for (int i = 0; i < n; i++) {
        sc_host_rx(&b->monitor, &f[i], NULL);
        if (sb_send(b->bus, &f[i])) {
            snprintf(err, errlen, "%s", sb_error(b->bus));
            return -1;
        }
    }
    b->sent_ns[period & 0xFFFF] = sb_now_ns();
    if (sb_flush(b->bus)) {
        snprintf(err, errlen, "%s", sb_error(b->bus));
        return -1;
    }
    sc_host_input(&b->monitor, in);
    if (b->pose) publish_pose(b, period);
    if (b->typed) publish_sensors(b, period, in);
    return 0;
}

/* Lockstep: no answer for --repeat (0.5 s): the period's frames again (fresh counters),
 * so that a controller that lost some of them, or one that (re)started since, gets
 * what it needs: the sensor frames, the period's command if it had one, and the SYNC of
 * the step.  A controller silent that long is forgotten (its counter sequences), so a
 * restarted one's first answer counts; that one reports idle, and the next command carries START
 * (sp_nodes_command). */
#define REPEAT_NS_DEFAULT 500000000LL

static int repeat_period(bus_link *b, long period, char *err, size_t errlen)
{
    sw_frame f[SP_NODES_MAX_TX + 1];
    int n = 0;
    for (int i = 0; i < b->n_period_tx; i++) f[n++] = b->period_tx[i]; /* SYNC last */
    for (int i = 0; i < n; i++) sw_protect(&b->nodes.tx, &f[i]);
    (void)period;
    /* a controller that has said nothing we could take for a repeat interval may have
     * restarted: its next frames are taken with any counter */
    if (sb_now_ns() - b->last_ctrl_ns >= b->repeat_ns) sp_nodes_forget_ctrl(&b->nodes);
    for (int i = 0; i < n; i++) {
        sc_host_rx(&b->monitor, &f[i], NULL); /* it follows our counters (same values) */
        if (sb_send(b->bus, &f[i])) {
            snprintf(err, errlen, "%s", sb_error(b->bus));
            return -1;
        }
    }
    if (sb_flush(b->bus)) {
        snprintf(err, errlen, "%s", sb_error(b->bus));
        return -1;
    }
    b->repeats++;
    return 0;
}

static int step(void *self, const sc_input *in, sc_output *out, long period, char *err,
                size_t errlen)
{
    (void)in;
    bus_link *b = self;
    if (b->lockstep) {
        int64_t t0 = sb_now_ns(), t_rep = t0;
        b->nodes.want_step = period;
        while (!sp_nodes_complete(&b->nodes, period, true)) {
            if (sb_now_ns() - t_rep > b->repeat_ns) {
                if (repeat_period(b, period, err, errlen)) return -1;
                t_rep = sb_now_ns();
            }
            if (sim_stop) {
                snprintf(err, errlen, "interrupted");
                return -1;
            }
            int64_t wait_us = (t_rep + b->repeat_ns - sb_now_ns()) / 1000 + 1;
            int r = rx_one(b, wait_us < 1 ? 1 : wait_us > 100000 ? 100000 : wait_us, err, errlen);
            if (r < 0) return -1;
            if (r == 0 && (double)(sb_now_ns() - t0) * 1e-9 > b->timeout) {
                snprintf(err, errlen, "%s: no torque commands for step %ld from the controller in "
                         "%g s: is snake-ctrl --lockstep running on this bus?", sb_name(b->bus),
                         period, b->timeout);
                return -1;
            }
        }
    } else {
        while (rx_one(b, 0, err, errlen) == 1) {}
        if (b->nodes.tau_fresh == 0) b->stale++;
    }
    const sp_nodes *s = &b->nodes;
    memset(out, 0, sizeof *out);
    for (int j = 0; j < s->n_joints; j++) {
        out->tau[j] = (float)s->tau[j];
        out->phi_ref[j] = b->telem_seen ? s->telem[SW_TEL_PHI_REF + j] : NAN;
    }
    const float *t = s->telem;
    out->heading = b->telem_seen ? t[SW_TEL_HEADING] : NAN;
    out->heading_cmd = b->telem_seen ? t[SW_TEL_HEADING_CMD] : NAN;
    out->speed = b->telem_seen ? t[SW_TEL_SPEED] : NAN;
    out->speed_cmd = b->telem_seen ? t[SW_TEL_SPEED_CMD] : NAN;
    out->gamma_c = b->telem_seen ? t[SW_TEL_GAMMA_C] : NAN;
    out->omega_c = b->telem_seen ? t[SW_TEL_OMEGA_C] : NAN;
    out->mode = (sc_mode)s->mode;
    out->faults = s->faults;
    return 0;
}

static int to_plant(void *self, const sc_output *out, int nj, long period, double *tau,
                    char *err, size_t errlen)
{
    (void)out;
    (void)period;
    (void)err;
    (void)errlen;
    bus_link *b = self;
    /* each joint node applies its command, held while fresh, none after its watchdog */
    double t[SW_MAX_JOINTS];
    sp_nodes_apply(&b->nodes, t);
    for (int j = 0; j < nj; j++) tau[j] = j < b->nodes.n_joints ? t[j] : 0.0;
    b->periods++;
    return 0;
}

/* The run's buffers (what sb_lat_init and calloc gave; any may be empty). */
static void sim_bus_free(bus_link *b, sb_lat *cyc)
{
    free(b->sent_ns);
    b->sent_ns = NULL;
    sb_lat_free(&b->rtt);
    sb_lat_free(cyc);
}

static json_t *bus_summary(bus_link *b, long misses, sb_lat *cyc)
{
    const sb_stats *st = sb_get_stats(b->bus);
    json_t *tx = json_object();
    run_bus_tx_by_id_json(tx, st->tx_by_id);
    uint64_t lost = b->nodes.rx.n.counter + st->rx_dropped;
    const uint8_t *cr = b->nodes.rejects; /* the controller's last CTRL_REJECTS frame */
    json_t *ctrl_rej = json_pack("{si si si si si}", "length", cr[0], "unknown_id", cr[1], "crc",
                                 cr[2], "counter", cr[3], "range", cr[4]);
    json_t *j = json_pack(
        "{ss ss sI so so sI sI sI sI s{sf sf sf} s{sf sf sf}}", "transport", sb_name(b->bus),
        "mode", b->lockstep ? "lockstep" : "realtime", "periods", (json_int_t)b->periods,
        "frames_by_id", tx, "plant_rx", run_bus_counts_json(&b->nodes.rx.n), "frames_lost",
        (json_int_t)lost, "stale_periods", (json_int_t)b->stale, "deadline_misses",
        (json_int_t)misses, "rx_frames", (json_int_t)st->rx_frames, "round_trip_us", "median",
        (double)sb_lat_quantile(&b->rtt, 0.5) * 1e-3, "p99",
        (double)sb_lat_quantile(&b->rtt, 0.99) * 1e-3, "max",
        (double)sb_lat_quantile(&b->rtt, 1.0) * 1e-3, "cycle_latency_us", "median",
        (double)sb_lat_quantile(cyc, 0.5) * 1e-3, "p99", (double)sb_lat_quantile(cyc, 0.99) * 1e-3,
        "max", (double)sb_lat_quantile(cyc, 1.0) * 1e-3);
    json_object_set_new(j, "ctrl_rejects", ctrl_rej);
    const sw_counts *fdc = sb_fd_get_counts(b->bus); /* the CAN FD layout's receiver */
    if (fdc) json_object_set_new(j, "plant_rx_fd", run_bus_counts_json(fdc));
    json_object_set_new(j, "stale_batches", json_integer((json_int_t)st->rx_stale_batches));
    json_object_set_new(j, "repeats", json_integer((json_int_t)b->repeats));
    const sb_fault_counts *fc = sb_fault_get_counts(b->bus);
    if (fc)
        json_object_set_new(j, "faults_injected",
                            json_pack("{sI sI sI sI sI sI sI sI sI sI}", "frames", (json_int_t)fc->frames,
                                      "dropped", (json_int_t)fc->dropped, "bursts", (json_int_t)fc->bursts,
                                      "duplicated", (json_int_t)fc->duplicated, "delayed",
                                      (json_int_t)fc->delayed, "reordered", (json_int_t)fc->reordered,
                                      "corrupted", (json_int_t)fc->corrupted, "replayed",
                                      (json_int_t)fc->replayed, "stalled", (json_int_t)fc->stalled,
                                      "killed", (json_int_t)fc->killed));
    json_object_set_new(j, "torque_watchdog",
                        json_pack("{sf sI sI sI}", "timeout_s", b->wd_timeout_s, "timeout_periods",
                                  (json_int_t)b->nodes.wd_periods, "trips",
                                  (json_int_t)b->nodes.wd_trips, "stopped_joint_periods",
                                  (json_int_t)b->nodes.wd_stopped));
    return j;
}

/* Lockstep and real time both start when the controller is there: its heartbeat. */
static int wait_for_ctrl(bus_link *b, char *err, size_t errlen)
{
    int64_t t0 = sb_now_ns();
    while (!b->nodes.status_seen) {
        if (sim_stop) return 1;
        int r = rx_one(b, 100000, err, errlen);
        if (r < 0) return -1;
        if (r == 0 && (double)(sb_now_ns() - t0) * 1e-9 > b->timeout) {
            snprintf(err, errlen, "%s: no heartbeat from the controller in %g s: start snake-ctrl "
                     "--bus %s on the same bus", sb_name(b->bus), b->timeout, sb_name(b->bus));
            return -1;
        }
    }
    sp_nodes_take(&b->nodes);
    b->last_echo = -1;
    return 0;
}

/* ---- navigation in another process (snake-nav), seam 2 ------------------------------
 * Per period k: the pose (motion capture) on SNAKE_POSE, the range scan on SNAKE_SCAN when
 * one is due, then wait for snake.nav_cmd_t of step k on SNAKE_NAV_CMD (tools/nav/nav_proc.h
 * has the contract).  The values cross as in snake-run's navigation (tools/nav/nav_run.c):
 * pose and scan in the same types, the command as float; its target, state and waypoint
 * fill the log's navigation columns. */
typedef struct {
    bus_link *b;
    nt_scn_setup setup;
    sp_range_sensor sensor;
    long scan_every;
    double ranges[SP_RANGE_MAX_BEAMS];
    float franges[SP_RANGE_MAX_BEAMS];
    bool have;            /* the command of the current step arrived */
    long want;            /* step whose command we wait for          */
    snake_nav_cmd_t cmd;  /* its content (target copied)             */
    snake_nav_cmd_t taken; /* the last command taken: the mission state */
    bool have_taken;
    double timeout;
    snake_rx_counts rx;   /* SNAKE_NAV_CMD messages taken and refused */
    snake_rx_sub *sub;
} remote_nav;

static const char *const nav_cols[] = { "target_x", "target_y", "nav_state", "waypoint" };

/* A command that passed snakelcm/lcm_rx.h's checks: heading and speed in NAV_CMD's valid
 * ranges, flags start/stop only, a decision state, a waypoint of this scenario. */
static void on_nav_cmd(const snake_nav_cmd_t *m, void *u)
{
    remote_nav *r = u;
    if (m->step != r->want) return; /* an old answer */
    r->cmd = *m;
    r->have = true;
}

static int nav_command(void *self, const run_loop *L, double *hc, double *vc, char *err,
                       size_t errlen)
{
    remote_nav *r = self;
    lcm_t *lcm = sb_lcm(r->b->bus);
    long k = L->period;
    double com[2], comd[2], hb = 0.0;
    sk_com(L->model, L->data, com, comd);
    for (int i = 0; i < L->model->n; i++) hb += L->data->q[2 + i];
    double rows[64][3], *rowp[64];
    int n = L->model->n < 64 ? L->model->n : 64;
    for (int i = 0; i < n; i++) {
        double vel[3];
        sk_link_pose(L->model, L->data, i, rows[i], vel);
        rowp[i] = rows[i];
    }
    r->want = k;
    r->have = false;
    snake_pose_t pose = { .step = k, .t = L->data->t, .com = { com[0], com[1] },
                          .com_vel = { comd[0], comd[1] }, .heading = hb / L->model->n,
                          .n_links = (int16_t)n, .links = rowp };
    snake_pose_t_publish(lcm, "SNAKE_POSE", &pose);
    snake_range_scan_t scan = { 0 };
    bool scanned = k % r->scan_every == 0;
    if (scanned) {
        double sp[3];
        int nb = sp_range_scan(&r->sensor, L->model, L->data, r->setup.obs, r->setup.n_obs, sp,
                               r->ranges);
        for (int i = 0; i < nb; i++) r->franges[i] = (float)r->ranges[i];
        scan = (snake_range_scan_t){ .step = k, .t = L->data->t, .origin = { sp[0], sp[1], sp[2] },
                                     .angle_min = (float)r->sensor.angle_min,
                                     .angle_step = (float)r->sensor.cfg.resolution,
                                     .range_max = (float)r->sensor.cfg.range_max,
                                     .n = (int16_t)nb, .ranges = r->franges };
        snake_range_scan_t_publish(lcm, "SNAKE_SCAN", &scan);
    }
    int64_t t0 = sb_now_ns(), t_pub = t0;
    while (!r->have) {
        if (sim_stop) {
            snprintf(err, errlen, "interrupted");
            return -1;
        }
        /* the CAN batches that arrive meanwhile queue in the bus */
        struct timeval tv = { 0, 100000 };
        int fd = lcm_get_fileno(lcm);
        fd_set fs;
        FD_ZERO(&fs);
        FD_SET(fd, &fs);
        if (select(fd + 1, &fs, NULL, NULL, &tv) > 0) lcm_handle(lcm);
        else if (sb_now_ns() - t_pub > 500000000LL && (double)(sb_now_ns() - t0) * 1e-9 <= r->timeout) {
            /* no answer in 0.5 s: snake-nav may have subscribed after we published (UDP
             * keeps nothing); publish again (it answers a repeated pose again), the
             * mission state first: a restarted snake-nav starts at its waypoint */
            if (r->have_taken) snake_nav_cmd_t_publish(lcm, "SNAKE_NAV_STATE", &r->taken);
            snake_pose_t_publish(lcm, "SNAKE_POSE", &pose);
            if (scanned) snake_range_scan_t_publish(lcm, "SNAKE_SCAN", &scan);
            t_pub = sb_now_ns();
        }
        else if ((double)(sb_now_ns() - t0) * 1e-9 > r->timeout) {
            snprintf(err, errlen, "%s: no navigation command for step %ld in %g s: is snake-nav "
                     "running on this bus?", sb_name(r->b->bus), k, r->timeout);
            return -1;
        }
    }
    r->taken = r->cmd;
    r->have_taken = true;
    *hc = (double)r->cmd.heading;
    *vc = (double)r->cmd.speed;
    return (r->cmd.flags & 2) ? 1 : 0; /* the mission is over */
}

static void nav_values(void *self, double *vals)
{
    const remote_nav *r = self;
    vals[0] = r->cmd.target[0];
    vals[1] = r->cmd.target[1];
    vals[2] = r->cmd.state;
    vals[3] = r->cmd.waypoint;
}

static int remote_nav_open(remote_nav *r, bus_link *b, const scn_scenario *s, run_commander *cmd,
                           char *err, size_t errlen)
{
    memset(r, 0, sizeof *r);
    r->b = b;
    r->timeout = b->timeout;
    if (!sb_lcm(b->bus)) {
        snprintf(err, errlen, "%s: a navigation scenario needs --bus lcm[:URL] (snake-nav is an "
                 "LCM process)", s->path);
        return -1;
    }
    if (nt_scn_build(s, &r->setup, err, errlen)) return -1;
    char e2[160];
    if (sp_range_init(&r->sensor, &r->setup.sensor, e2, sizeof e2)) {
        snprintf(err, errlen, "%s: %s", s->path, e2);
        return -1;
    }
    long k = lround(1.0 / (r->setup.sensor_rate * s->timing.control_period));
    r->scan_every = k < 1 ? 1 : k;
    const snake_rx_nav_limits lim = { SW_MAX_HEADING, SW_MAX_SPEED,
                                      (int)(SW_NAV_FLAG_START | SW_NAV_FLAG_STOP), SN_N_STATES,
                                      r->setup.nav.n_waypoints };
    r->sub = snake_rx_subscribe_nav_cmd(sb_lcm(b->bus), "SNAKE_NAV_CMD", &lim, on_nav_cmd, r, &r->rx,
                                        "snake-sim");
    if (!r->sub) {
        snprintf(err, errlen, "cannot subscribe to SNAKE_NAV_CMD");
        return -1;
    }
    memset(cmd, 0, sizeof *cmd);
    cmd->name = "nav-lcm";
    cmd->self = r;
    cmd->command = nav_command;
    cmd->n_cols = 4;
    cmd->col_names = nav_cols;
    cmd->cols = nav_values;
    return 0;
}

static int run_bus(const sim_options *o)
{
    const char *spec = sim_mode_opt(o, "bus"), *out_dir = o->out;
    const char *tmo = sim_mode_opt(o, "timeout"), *wdo = sim_mode_opt(o, "torque-timeout");
    bool lockstep = sim_mode_opt(o, "lockstep") != NULL, rt = sim_mode_opt(o, "realtime") != NULL;
    bool quiet = o->quiet;
    char serr[512];
    if (sb_check_spec(spec, serr, sizeof serr)) return sim_usage_error("%s", serr);
    if (lockstep == rt) return sim_usage_error("--bus needs exactly one of --lockstep, --realtime");
    if (!o->arg) return sim_usage_error("--bus needs a SCENARIO.json");
    if (!out_dir || !*out_dir)
        return sim_usage_error("--bus needs --out DIR (log.csv and summary.json go there)");
    double timeout = 10.0;
    if (tmo && cli_seconds("--timeout", tmo, 1e6, &timeout)) return 2;
    const char *rpo = sim_mode_opt(o, "repeat");
    double repeat_s = (double)REPEAT_NS_DEFAULT * 1e-9;
    if (rpo && cli_number("--repeat", rpo, 0.001, 1e6, &repeat_s)) return 2; /* s */
    double wd_s = -1.0; /* < 0: SP_NODES_WATCHDOG_DEFAULT control periods */
    if (wdo && cli_seconds0("--torque-timeout", wdo, 1e6, &wd_s)) return 2; /* 0: no watchdog */
    char err[1024];
    scn_scenario s;
    if (scn_load_file(&s, o->arg, app_sections, app_n_sections, err, sizeof err)) {
        /* a signal while the scenario was being read (a FIFO, a slow file system): ended
         * as interrupted before anything ran; nothing written */
        if (sim_stop) {
            fprintf(stderr, "snake-sim: %s: interrupted while reading the scenario\n", o->arg);
            return 130;
        }
        fprintf(stderr, "snake-sim: %s\n", err);
        return 2;
    }
    if (o->duration > 0) s.timing.duration = o->duration;
    run_fill_defaults(&s);
    if (run_check_settings(&s, err, sizeof err)) {
        fprintf(stderr, "snake-sim: %s\n", err);
        scn_free(&s);
        return 2;
    }
    if (nt_scn_present(&s) && !lockstep) {
        fprintf(stderr, "snake-sim: %s: navigation runs over the bus are lockstep only\n", o->arg);
        scn_free(&s);
        return 2;
    }
    {
        /* The bus budget of this configuration (docs/wire.md, "Bus load"). */
        char bmsg[512];
        int over = app_bus_budget(&s, 0, bmsg, sizeof bmsg);
        if (over == 1 && !sim_mode_opt(o, "allow-overload")) {
            fprintf(stderr, "snake-sim: %s: %s (--allow-overload runs it anyway)\n", o->arg, bmsg);
            scn_free(&s);
            return 2;
        }
        if (over == 1 && !quiet) fprintf(stderr, "snake-sim: warning: %s\n", bmsg);
    }

    static bus_link b;
    memset(&b, 0, sizeof b);
    b.lockstep = lockstep;
    b.commands = sim_mode_opt(o, "no-commands") == NULL;
    b.timeout = timeout;
    b.repeat_ns = llround(repeat_s * 1e9);
    b.last_echo = -1;
    long every = lround(0.1 / s.timing.control_period);
    sp_nodes_init(&b.nodes, s.robot.links, every < 1 ? 1 : every);
    /* The joint nodes' command watchdog, in whole periods of the plant's clock (at least
     * one: a command is always applied for the period it arrived for). */
    if (wd_s < 0) {
        wd_s = SP_NODES_WATCHDOG_DEFAULT * s.timing.control_period;
    } else if (wd_s > 0) {
        double k = ceil(wd_s / s.timing.control_period - 1e-9);
        sp_nodes_set_watchdog(&b.nodes, k < 1 ? 1 : (long)k);
    } else {
        sp_nodes_set_watchdog(&b.nodes, 0);
    }
    b.wd_timeout_s = wd_s;
    sc_host_init(&b.monitor, s.robot.links, s.timing.control_period);
    long n_periods = (long)floor(s.timing.duration / s.timing.control_period + 0.5);
    sb_lat cyc = {0};
    b.sent_ns = calloc(65536, sizeof *b.sent_ns);
    if (!b.sent_ns || sb_lat_init(&b.rtt, (size_t)n_periods + 16) ||
        sb_lat_init(&cyc, (size_t)n_periods + 16)) {
        fprintf(stderr, "snake-sim: out of memory for %ld periods' latencies\n", n_periods);
        sim_bus_free(&b, &cyc);
        scn_free(&s);
        return 1;
    }
    /* --faults, else the scenario's bus.faults for the plant's frames */
    const char *faults = sim_mode_opt(o, "faults");
    if (!faults) faults = run_bus_faults(&s, 0);
    sb_fault_spec fs;
    if (faults && sb_fault_parse(faults, &fs, err, sizeof err)) {
        scn_free(&s);
        sim_bus_free(&b, &cyc);
        return sim_usage_error("%s", err);
    }
    b.bus = sb_open(spec, err, sizeof err);
    if (b.bus && faults) b.bus = sb_fault(b.bus, faults, err, sizeof err);
    b.bus = run_bus_apply_layout(&s, b.bus, err, sizeof err);
    if (!b.bus) {
        fprintf(stderr, "snake-sim: %s\n", err);
        scn_free(&s);
        sim_bus_free(&b, &cyc);
        return 1;
    }
    b.pose = sim_mode_opt(o, "pose") != NULL;
    b.typed = sim_mode_opt(o, "typed") != NULL;
    if ((b.pose || b.typed) && !sb_lcm(b.bus)) {
        fprintf(stderr, "snake-sim: --pose and --typed publish LCM messages: they need --bus lcm[:URL]\n");
        sb_close(b.bus);
        sim_bus_free(&b, &cyc);
        return 2;
    }
    run_link link = { .name = lockstep ? "bus-lockstep" : "bus-realtime", .self = &b,
                      .to_ctrl = to_ctrl, .to_plant = to_plant, .step = step };
    char sum_path[4200];
    snprintf(sum_path, sizeof sum_path, "%s/summary.json", out_dir);
    /* log.csv and/or log.bin as the scenario's analysis.log_format says (run_logs.h) */
    atomic_file sum = { 0 };
    run_logs log;
    memset(&log, 0, sizeof log);
    if (dirs_make(out_dir) || run_logs_open(&log, out_dir, s.analysis.log_format, err, sizeof err) ||
        atomic_file_open(&sum, sum_path, err, sizeof err)) {
        fprintf(stderr, "snake-sim: %s\n", errno ? strerror(errno) : err);
        run_logs_abort(&log);
        sb_close(b.bus);
        sim_bus_free(&b, &cyc);
        return 1;
    }
    /* A navigation scenario: the commands come from snake-nav over LCM, relayed as NAV_CMD. */
    static remote_nav rn;
    run_commander navcmd, *cmdp = NULL;
    if (nt_scn_present(&s)) {
        if (remote_nav_open(&rn, &b, &s, &navcmd, err, sizeof err)) {
            fprintf(stderr, "snake-sim: %s\n", err);
            run_logs_abort(&log);
            atomic_file_abort(&sum);
            sb_close(b.bus);
            sim_bus_free(&b, &cyc);
            return 2;
        }
        cmdp = &navcmd;
    }
    run_loop *L = calloc(1, sizeof *L);
    int lrc = !L || run_loop_init(L, &s, &link, cmdp, run_logs_csv(&log), err, sizeof err);
    if (!lrc && run_logs_attach(&log, L, err, sizeof err)) {
        run_loop_free(L);
        lrc = 1;
    }
    if (lrc) {
        fprintf(stderr, "snake-sim: %s\n", L ? err : "out of memory");
        run_logs_abort(&log);
        atomic_file_abort(&sum);
        sb_close(b.bus);
        sim_bus_free(&b, &cyc);
        free(L);
        scn_free(&s);
        return 2;
    }
    b.L = L;
    int rc = wait_for_ctrl(&b, err, sizeof err);
    long misses = 0;
    int64_t t0 = sb_now_ns(), w0 = t0;
    const int64_t tc_ns = llround(s.timing.control_period * 1e9);
    int64_t deadline = t0;
    while (rc == 0 && !sim_stop) {
        if (rt) {
            sb_sleep_until_ns(deadline);
            if (sim_stop) break;
        }
        rc = run_loop_period(L, err, sizeof err);
        if (rt) {
            int64_t done = sb_now_ns();
            sb_lat_add(&cyc, done - deadline);
            deadline += tc_ns;
            if (done > deadline) misses++;
        }
    }
    double wall = (double)(sb_now_ns() - w0) * 1e-9;
    /* Tell the controller that no step L->period follows (SYNC with the end flag). */
    sw_frame endf;
    sw_pack_sync_flags(&b.nodes.tx, &endf, (uint16_t)(L->period & 0xFFFF), SW_SYNC_FLAG_END);
    if (sb_send(b.bus, &endf) == 0) sb_flush(b.bus);
    /* Whatever ends the run, what ran is written: the log's rows are the periods done (a
     * period cut short left no row) and the summary says "completed": false with the
     * reason.  SIGINT/SIGTERM/SIGHUP (sim_stop): exit 130; a lost peer (timeout) or a
     * failed period (runaway, bus error): the reason on stderr, exit 1. */
    const bool interrupted = sim_stop != 0;
    const bool failed = rc < 0 && !interrupted;
    if (failed) fprintf(stderr, "snake-sim: %s\n", err);
    json_t *root = json_object();
    json_object_set_new(root, "scenario", json_string(o->arg));
    json_object_set_new(root, "program", json_string("snake-sim"));
    json_object_set_new(root, "link", json_string(link.name));
    json_object_set_new(root, "commands", json_string(b.commands ? "schedule" : "bus"));
    json_object_set_new(root, "completed", json_boolean(!interrupted && !failed));
    if (failed) json_object_set_new(root, "error", json_string(err));
    json_object_set_new(root, "settings", scn_settings_json(&s));
    json_object_set_new(root, "metrics", run_metrics(L));
    json_object_set_new(root, "bus", bus_summary(&b, misses, &cyc));
    if (sb_lcm(b.bus)) {
        /* the LCM messages refused where they entered (snakelcm/lcm_rx.h), by reason */
        const snake_rx_counts *rxc[2] = { sb_lcm_rx_counts(b.bus), &rn.rx };
        json_object_set_new(root, "lcm_rx", nt_lcm_rx_json(rxc, cmdp ? 2 : 1));
    }
    int werr = json_dumpf(root, sum.f, JSON_INDENT(2) | JSON_REAL_PRECISION(15)) != 0;
    werr |= fputc('\n', sum.f) == EOF;
    if (!quiet) {
        char lognames[64];
        run_logs_names(&log, lognames, sizeof lognames);
        json_t *bs = json_object_get(root, "bus");
        json_t *r = json_object_get(bs, "round_trip_us");
        printf("snake-sim: %s %s: %ld periods in %.3g s; round trip median %.1f us, p99 %.1f us, "
               "max %.1f us; %ld deadline misses, %ld stale periods, %lld frames lost; wrote "
               "%s/%s, %s/summary.json%s\n",
               sb_name(b.bus), lockstep ? "lockstep" : "realtime", b.periods, wall,
               json_number_value(json_object_get(r, "median")),
               json_number_value(json_object_get(r, "p99")),
               json_number_value(json_object_get(r, "max")), misses, b.stale,
               (long long)json_integer_value(json_object_get(bs, "frames_lost")), out_dir, lognames, out_dir,
               interrupted ? " (interrupted)" : failed ? " (incomplete)" : "");
    }
    json_decref(root);
    run_loop_free(L);
    free(L);
    if (cmdp) snake_rx_unsubscribe(sb_lcm(b.bus), rn.sub);
    sb_close(b.bus);
    sim_bus_free(&b, &cyc);
    scn_free(&s);
    if (werr || run_logs_commit(&log, !interrupted && !failed, err, sizeof err) ||
        atomic_file_commit(&sum, err, sizeof err)) {
        fprintf(stderr, "snake-sim: %s\n", err);
        run_logs_abort(&log);
        atomic_file_abort(&sum);
        return 1;
    }
    return interrupted ? 130 : failed ? 1 : 0;
}

const sim_mode sim_mode_bus = {
    "bus",
    bus_opts,
    "  snake-sim --bus can:IFACE|lcm[:URL] --lockstep|--realtime SCENARIO.json --out DIR\n"
    "            [--timeout S] [--no-commands] [--pose] [--typed] [--torque-timeout S]\n"
    "            [--faults SPEC] [--repeat S] [--allow-overload]\n"
    "            [--quiet] [--duration S]\n"
    "      the plant with its joint nodes and sensors on a bus, with snake-ctrl as the\n"
    "      controller (docs/processes.md); writes DIR/log.csv (as snake-run) and\n"
    "      DIR/summary.json (with round-trip latency, misses, frames lost); the robot and\n"
    "      friction come from the scenario.  --no-commands: the scenario's commands are not\n"
    "      sent (a navigation host or cansend sends NAV_CMD); --timeout: seconds to wait for\n"
    "      the controller (10); LCM only: --pose publishes snake.pose_t (SNAKE_POSE),\n"
    "      --typed snake.sensors_t (SNAKE_SENSORS) every period; --torque-timeout S: a\n"
    "      joint node with no new torque command for S seconds drives none (default 3\n"
    "      control periods; 0: holds the last forever); SIGINT/SIGTERM/SIGHUP:\n"
    "      the periods run are written, summary.json says \"completed\": false, exit 130;\n"
    "      --faults SPEC: inject faults into the frames the plant sends (drop=P,\n"
    "      burst=P:S, dup=P, delay=P:S, reorder=P, corrupt=P, replay=P:N, stall=T:S,\n"
    "      kill=T, seed=N; docs/faults.md; default: the scenario's bus.faults, its plant\n"
    "      side); --repeat S: lockstep, the period's frames\n"
    "      are sent again after S s without an answer (0.5; a lost frame costs S);\n"
    "      SIGUSR1: a new start request (START in the next command: a controller in safe\n"
    "      stop resumes);\n"
    "      a lost controller or navigation (--timeout) or a failed period: the same with\n"
    "      \"error\", exit 1 (docs/faults.md)\n"
    "      a configuration above 70 % worst-case load of 1 Mbit/s CAN (snake-busload) is\n"
    "      refused with the figures (exit 2) unless --allow-overload\n"
    "  examples:\n"
    "      snake-sim --bus lcm --lockstep scenarios/paper_heading_45.json --out out/ls\n"
    "      snake-sim --bus can:vcan0 --realtime scenarios/paper_heading_45.json --out out/rt \\\n"
    "                --duration 10\n",
    run_bus,
    "SCENARIO.json",
};
