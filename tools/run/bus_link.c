/* bus_link.c: the in-memory CAN bus link of snake-run (see bus_link.h). */
#include "bus_link.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "snakeplant/nodes.h"
#include "snakebus/sb_bus.h"
#include "snakectl/sc_host.h"
#include "snakewire/sw_busload.h"
#include "snakewire/sw_values.h"

#define MEM_QUEUE 1024 /* frames each way; one period needs fewer than 100 */
/* With faults: a stall's held frames (at most sb_fault's 4096) go at once */
#define MEM_QUEUE_FAULTS 8192

typedef struct {
    sb_bus *plant_end, *ctrl_end;
    sp_nodes nodes;
    sc_host cs;
    sc_input in; /* the input the controller was given this period */
    bool lossy;  /* faults injected: real-time semantics (below)     */
    int64_t now_ns; /* simulated time of the period, the faults' clock */
    long ctrl_unread; /* frames sent to a stopped or dead controller   */
    int64_t rx_ns;    /* the last receive time converted (sim_rx_us) ... */
    uint32_t rx_us;   /* ... and its value (rx_ns < 0: none yet)         */
    /* The values link (run_bus_open: no faults, the classic layout): each end gets what
     * the frames would bring it, without the frames (values_to_ctrl, values_to_plant). */
    bool values;
    uint64_t *tx_by_id[2]; /* frames each end would have sent, 0x800 each */
} mem_link;

#define RX_BATCH 64 /* frames taken from the bus per sb_recv_many */

/* ---- the scenario's "bus" section: {"faults": SPEC | {"plant": SPEC, "controller": SPEC}} */

typedef struct {
    char *spec[2]; /* plant, controller (NULL: none) */
    run_bus_cfg cfg; /* layout and bit rates (bitrate 0: the defaults) */
    int frames;      /* "carry": 1 "frames" (always the encoded frames), 0 "values" */
} bus_scn;

static void bus_scn_free(void *data)
{
    bus_scn *b = data;
    if (!b) return;
    free(b->spec[0]);
    free(b->spec[1]);
    free(b);
}

/* The layout and rates of a section (the defaults where it set none: --faults alone). */
static run_bus_cfg run_bus_settings_of(const bus_scn *b)
{
    run_bus_cfg d = { 0, SW_BUSLOAD_BITRATE, SW_BUSLOAD_FD_DATA_BITRATE };
    return (b && b->cfg.bitrate > 0.0) ? b->cfg : d;
}

static int bus_scn_spec(scn_ctx *ctx, const json_t *v, const char *path, const char *key, char **out)
{
    if (!json_is_string(v)) return scn_fail(ctx, path, key, "must be a fault spec string (docs/faults.md)");
    const char *spec = json_string_value(v);
    sb_fault_spec fs;
    char e[256];
    if (sb_fault_parse(spec, &fs, e, sizeof e))
        return scn_fail(ctx, path, key, "%s", strncmp(e, "--faults: ", 10) == 0 ? e + 10 : e);
    *out = strdup(spec);
    return *out ? 0 : scn_fail(ctx, path, key, "out of memory");
}

static int bus_scn_parse(scn_ctx *ctx, const json_t *v, void **data)
{
    static const char *const keys[] = { "faults", "layout", "bitrate", "data_bitrate", "carry", NULL };
    static const char *const carries[] = { "values", "frames", NULL };
    static const char *const sides[] = { "plant", "controller", NULL };
    static const char *const layouts[] = { "classic", "fd", NULL };
    if (scn_expect_object(ctx, v, "bus") || scn_check_keys(ctx, v, "bus", keys)) return -1;
    bus_scn *b = calloc(1, sizeof *b);
    if (!b) return scn_fail(ctx, "bus", NULL, "out of memory");
    *data = b;
    b->cfg.bitrate = SW_BUSLOAD_BITRATE;
    b->cfg.data_bitrate = SW_BUSLOAD_FD_DATA_BITRATE;
    if (scn_get_enum(ctx, v, "bus", "layout", layouts, &b->cfg.fd) ||
        scn_get_enum(ctx, v, "bus", "carry", carries, &b->frames) ||
        scn_get_number(ctx, v, "bus", "bitrate", 1e4, 1e6, &b->cfg.bitrate) ||
        scn_get_number(ctx, v, "bus", "data_bitrate", 1e5, 1.6e7, &b->cfg.data_bitrate))
        return -1;
    if (!b->cfg.fd && json_object_get(v, "data_bitrate"))
        return scn_fail(ctx, "bus", "data_bitrate", "is a CAN FD setting: give \"layout\": \"fd\" too");
    const json_t *f = json_object_get(v, "faults");
    if (!f) return 0;
    if (json_is_object(f)) {
        if (scn_check_keys(ctx, f, "bus.faults", sides)) return -1;
        for (int i = 0; i < 2; i++) {
            const json_t *side = json_object_get(f, sides[i]);
            if (side && bus_scn_spec(ctx, side, "bus.faults", sides[i], &b->spec[i])) return -1;
        }
        return 0;
    }
    if (bus_scn_spec(ctx, f, "bus", "faults", &b->spec[0])) return -1;
    b->spec[1] = strdup(b->spec[0]);
    return b->spec[1] ? 0 : scn_fail(ctx, "bus", "faults", "out of memory");
}

static json_t *bus_scn_dump(const void *data)
{
    const bus_scn *b = data;
    json_t *f = json_object();
    if (b->spec[0]) json_object_set_new(f, "plant", json_string(b->spec[0]));
    if (b->spec[1]) json_object_set_new(f, "controller", json_string(b->spec[1]));
    const run_bus_cfg c = run_bus_settings_of(b);
    json_t *o = json_pack("{so ss sf}", "faults", f, "layout", c.fd ? "fd" : "classic",
                          "bitrate", c.bitrate);
    if (c.fd) json_object_set_new(o, "data_bitrate", json_real(c.data_bitrate));
    json_object_set_new(o, "carry", json_string(b->frames ? "frames" : "values"));
    return o;
}

const scn_section run_bus_section = { "bus", bus_scn_parse, bus_scn_dump, bus_scn_free };

const char *run_bus_faults(const scn_scenario *s, int ctrl_side)
{
    const bus_scn *b = scn_ext_data(s, "bus");
    return b ? b->spec[ctrl_side ? 1 : 0] : NULL;
}

int run_bus_set_faults(scn_scenario *s, const char *plant, const char *ctrl, char *err, size_t errlen)
{
    const char *in[2] = { plant, ctrl };
    sb_fault_spec fs;
    for (int i = 0; i < 2; i++)
        if (in[i] && sb_fault_parse(in[i], &fs, err, errlen)) return -1;
    bus_scn *b = scn_ext_data(s, "bus");
    if (!b) {
        if (s->n_ext >= SCN_MAX_EXT || !(b = calloc(1, sizeof *b))) {
            snprintf(err, errlen, "--faults: no room for the bus settings");
            return -1;
        }
        s->ext[s->n_ext].section = &run_bus_section;
        s->ext[s->n_ext].data = b;
        s->n_ext++;
    }
    for (int i = 0; i < 2; i++) {
        char *c = in[i] ? strdup(in[i]) : NULL;
        if (in[i] && !c) {
            snprintf(err, errlen, "--faults: out of memory");
            return -1;
        }
        free(b->spec[i]);
        b->spec[i] = c;
    }
    return 0;
}

static int64_t sim_clock(void *ctx);
static int values_to_ctrl(mem_link *m, const run_sensors *s, double hc, double vc, long period,
                          sc_input *in, char *err, size_t errlen);
static int values_to_plant(mem_link *m, const sc_output *out, int nj, long period, double *tau,
                           char *err, size_t errlen);

/* A receive time of the in-memory bus (the simulated send time, sim_clock) on the
 * controller's clock: the time of its period, sc_host_step_t_us, exactly as the period's
 * own t_us, so that a frame sent and taken in one period arrives at that period's time. */
static uint32_t sim_rx_us(mem_link *m, int64_t t_ns)
{
    /* the frames of a period share their time: convert it once */
    if (t_ns != m->rx_ns || m->rx_ns < 0) {
        m->rx_us = sc_host_step_t_us(llround((double)t_ns / (m->cs.tc * 1e9)), m->cs.tc);
        m->rx_ns = t_ns;
    }
    return m->rx_us;
}

static int drain_to_ctrl(mem_link *m, long period, char *err, size_t errlen)
{
    sw_frame f[RX_BATCH];
    int64_t t_ns[RX_BATCH];
    int synced = 0, k;
    /* a stopped (stall=) or dead (kill=) controller reads nothing: what is sent to it
     * meanwhile is lost, as in a receive queue that overflows */
    const bool deaf = sb_fault_silent(m->ctrl_end);
    while ((k = sb_recv_many(m->ctrl_end, f, t_ns, RX_BATCH)) > 0) {
        if (deaf) {
            m->ctrl_unread += k;
            continue;
        }
        for (int i = 0; i < k; i++)
            synced |= sc_host_rx_at(&m->cs, &f[i], sim_rx_us(m, t_ns[i]), NULL) == 1;
        if (k < RX_BATCH) break; /* fewer than asked: none left (one thread sends) */
    }
    if (m->lossy) return 0; /* a lost SYNC is a period without news, as in real time */
    if (!synced || m->cs.step != period) {
        snprintf(err, errlen, "in-memory bus: period %ld: the SYNC frame did not arrive", period);
        return -1;
    }
    return 0;
}

static int to_ctrl(void *self, const run_sensors *s, double hc, double vc, long period,
                   sc_input *in, char *err, size_t errlen)
{
    mem_link *m = self;
    if (m->values) return values_to_ctrl(m, s, hc, vc, period, in, err, errlen);
    /* the period's simulated time: the in-memory bus stamps it on the frames sent (their
     * receive times), and the faults run on it */
    m->now_ns = llround((double)period * m->cs.tc * 1e9);
    sw_frame f[SP_NODES_MAX_TX];
    int n = sp_nodes_sense(&m->nodes, s->phi, s->phi_rate, s->imu_yaw, s->imu_rate, s->vel, f);
    n += sp_nodes_command(&m->nodes, period, hc, vc, &f[n]);
    sp_nodes_sync(&m->nodes, period, &f[n++]);
    if (sb_send_many(m->plant_end, f, n) || sb_flush(m->plant_end)) {
        snprintf(err, errlen, "%s", sb_error(m->plant_end));
        return -1;
    }
    if (drain_to_ctrl(m, period, err, errlen)) return -1;
    sc_host_input(&m->cs, in);
    /* with faults the controller's clock is its own (the period), as snake-ctrl
     * --realtime's: a lost SYNC does not stop it */
    if (m->lossy) in->t_us = sc_host_step_t_us(period, m->cs.tc);
    m->in = *in;
    return 0;
}

static int to_plant(void *self, const sc_output *out, int nj, long period, double *tau,
                    char *err, size_t errlen)
{
    mem_link *m = self;
    if (m->values) return values_to_plant(m, out, nj, period, tau, err, errlen);
    sw_frame f[SC_PORT_MAX_TX];
    int n = sc_host_output(&m->cs, out, &m->in, false, f);
    if (sb_send_many(m->ctrl_end, f, n) || sb_flush(m->ctrl_end)) {
        snprintf(err, errlen, "%s", sb_error(m->ctrl_end));
        return -1;
    }
    sw_frame g[RX_BATCH];
    int k;
    while ((k = sb_recv_many(m->plant_end, g, NULL, RX_BATCH)) > 0) {
        for (int i = 0; i < k; i++) sp_nodes_rx(&m->nodes, &g[i]);
        if (k < RX_BATCH) break; /* none left */
    }
    /* with faults, the joints apply what came (held, the watchdog), as in real time */
    if (!m->lossy && !sp_nodes_complete(&m->nodes, period, false)) {
        snprintf(err, errlen, "in-memory bus: period %ld: torque or status frames missing", period);
        return -1;
    }
    if (nj != m->nodes.n_joints) {
        snprintf(err, errlen, "in-memory bus: %d joints asked, the nodes drive %d", nj,
                 m->nodes.n_joints);
        return -1;
    }
    /* what the joint nodes drive, as on a bus run (sp_nodes_apply: torque, hold, watchdog) */
    sp_nodes_apply(&m->nodes, tau);
    return 0;
}

/* ---- the values link ------------------------------------------------------------
 * Without faults, on the classic layout, the in-memory bus delivers every frame in the
 * period it is sent, in order, whole.  What the receivers make of the signal frames
 * (JOINT_STATE, IMU, BODY_VEL, TORQUE_CMD) is then a function of their values alone:
 * the scaled counts the packers store, as the decoder reads them back (sw_value_*), and
 * the period's receive time; the values link writes those into the port's input and the
 * nodes' torques directly.  The frames that carry state (NAV_CMD when due, SYNC,
 * CTRL_REJECTS, CTRL_STATUS) are still packed and taken by the real receivers
 * (sc_host_rx_at, sp_nodes_rx).  Every frame is counted as sent, and the ones standing
 * for values as accepted, so the summary is the same.  tests/bus/test_values_link.sh
 * holds every shipped scenario's outputs to those of the frames, tests/test_values_link.c
 * each period's controller input and joint torques. */

static void values_sent(mem_link *m, int end, uint16_t id)
{
    m->tx_by_id[end][id]++;
}

static int values_to_ctrl(mem_link *m, const run_sensors *s, double hc, double vc, long period,
                          sc_input *in, char *err, size_t errlen)
{
    m->now_ns = llround((double)period * m->cs.tc * 1e9);
    const uint32_t t_rx = sim_rx_us(m, m->now_ns);
    sc_port *p = &m->cs.port;
    sc_input *v = &p->in;
    const int nj = m->nodes.n_joints;
    /* JOINT_STATE_1..J, IMU, BODY_VEL (sp_nodes_sense), as sc_port_rx takes them */
    for (int j = 0; j < nj; j++) {
        v->phi[j] = sw_value_angle((float)s->phi[j]);
        v->phi_rate[j] = sw_value_rate((float)s->phi_rate[j]);
        v->joints_fresh |= (uint64_t)1 << j;
        v->t_rx_joint[j] = t_rx;
        values_sent(m, 0, (uint16_t)(SW_ID_JOINT_BASE + j));
    }
    v->imu_yaw = sc_port_take_yaw(p, sw_value_yaw_raw(sp_nodes_imu_yaw(s->imu_yaw)));
    v->imu_rate = sw_value_rate((float)s->imu_rate);
    v->fresh |= SC_IN_IMU;
    v->t_rx_in[0] = t_rx;
    v->vel[0] = sw_value_vel((float)s->vel[0]);
    v->vel[1] = sw_value_vel((float)s->vel[1]);
    v->fresh |= SC_IN_VEL;
    v->t_rx_in[1] = t_rx;
    v->rx_stamped = true;
    values_sent(m, 0, SW_ID_IMU);
    values_sent(m, 0, SW_ID_BODY_VEL);
    p->rx.n.ok += (uint32_t)nj + 2u;
    /* NAV_CMD when due, and the SYNC: frames, to the controller's receiver */
    sw_frame f[2];
    int n = sp_nodes_command(&m->nodes, period, hc, vc, &f[0]);
    sp_nodes_sync(&m->nodes, period, &f[n++]);
    int synced = 0;
    for (int i = 0; i < n; i++) {
        values_sent(m, 0, f[i].id);
        synced |= sc_host_rx_at(&m->cs, &f[i], t_rx, NULL) == 1;
    }
    if (!synced || m->cs.step != period) {
        snprintf(err, errlen, "in-memory bus: period %ld: the SYNC frame did not arrive", period);
        return -1;
    }
    sc_host_input(&m->cs, in);
    return 0;
}

static int values_to_plant(mem_link *m, const sc_output *out, int nj, long period, double *tau,
                           char *err, size_t errlen)
{
    sp_nodes *s = &m->nodes;
    if (nj != s->n_joints) {
        snprintf(err, errlen, "in-memory bus: %d joints asked, the nodes drive %d", nj, s->n_joints);
        return -1;
    }
    /* sc_port_output's frames: the torque groups as values (counted as sent and taken),
     * the rest (sc_port_output_tail: the fault bookkeeping, the rejects when due, the
     * status) as frames, to the nodes' receiver */
    const int groups = sw_torque_groups((uint8_t)nj);
    for (int g = 0; g < groups; g++) values_sent(m, 1, (uint16_t)(SW_ID_TORQUE_BASE + g));
    s->rx.n.ok += (uint32_t)groups;
    for (int j = 0; j < nj; j++) {
        s->tau[j] = (double)sw_value_torque(out->tau[j]);
        s->tau_fresh |= (uint64_t)1 << j;
    }
    sw_frame f[2];
    const int n = sc_port_output_tail(&m->cs.port, out, (uint16_t)(m->cs.step & 0xFFFF), f);
    for (int i = 0; i < n; i++) {
        values_sent(m, 1, f[i].id);
        sp_nodes_rx(s, &f[i]);
    }
    if (!sp_nodes_complete(s, period, false)) {
        snprintf(err, errlen, "in-memory bus: period %ld: torque or status frames missing", period);
        return -1;
    }
    sp_nodes_apply(s, tau);
    return 0;
}

json_t *run_bus_counts_json(const sw_counts *c)
{
    return json_pack("{sI sI sI sI sI sI}", "ok", (json_int_t)c->ok, "length",
                     (json_int_t)c->length, "unknown_id", (json_int_t)c->unknown_id, "crc",
                     (json_int_t)c->crc, "counter", (json_int_t)c->counter, "range",
                     (json_int_t)c->range);
}

void run_bus_tx_by_id_json(json_t *obj, const uint64_t tx_by_id[0x800])
{
    for (int id = 0; id < 0x800; id++) {
        if (!tx_by_id[id]) continue;
        char key[8];
        snprintf(key, sizeof key, "0x%03X", id);
        json_object_set_new(obj, key, json_integer((json_int_t)tx_by_id[id]));
    }
}

static json_t *run_bus_fault_counts_json(const sb_fault_counts *fc);

static json_t *summary(void *self)
{
    mem_link *m = self;
    json_t *tx = json_object();
    sb_bus *ends[2] = { m->plant_end, m->ctrl_end };
    for (int e = 0; e < 2; e++)
        run_bus_tx_by_id_json(tx, m->values ? m->tx_by_id[e] : sb_get_stats(ends[e])->tx_by_id);
    json_t *j = json_pack("{ss ss so so so}", "transport", "mem", "carry",
                          m->values ? "values" : "frames", "frames_by_id", tx, "ctrl_rx",
                          run_bus_counts_json(&m->cs.port.rx.n), "plant_rx",
                          run_bus_counts_json(&m->nodes.rx.n));
    const sw_counts *pc = sb_fd_get_counts(m->plant_end), *cc = sb_fd_get_counts(m->ctrl_end);
    if (pc && cc) {
        json_object_set_new(j, "layout", json_string("fd"));
        json_object_set_new(j, "ctrl_rx_fd", run_bus_counts_json(cc));
        json_object_set_new(j, "plant_rx_fd", run_bus_counts_json(pc));
    }
    if (m->lossy) {
        json_t *inj = json_object();
        const char *side[2] = { "plant", "controller" };
        for (int e = 0; e < 2; e++) {
            const sb_fault_counts *fc = sb_fault_get_counts(ends[e]);
            if (fc) json_object_set_new(inj, side[e], run_bus_fault_counts_json(fc));
        }
        json_object_set_new(j, "faults_injected", inj);
        json_object_set_new(j, "ctrl_unread", json_integer((json_int_t)m->ctrl_unread));
        json_object_set_new(j, "torque_watchdog",
                            json_pack("{sI sI}", "trips", (json_int_t)m->nodes.wd_trips,
                                      "stopped_joint_periods", (json_int_t)m->nodes.wd_stopped));
    }
    return j;
}

static json_t *run_bus_fault_counts_json(const sb_fault_counts *fc)
{
    return json_pack("{sI sI sI sI sI sI sI sI sI sI}", "frames", (json_int_t)fc->frames, "dropped",
                     (json_int_t)fc->dropped, "bursts", (json_int_t)fc->bursts, "duplicated",
                     (json_int_t)fc->duplicated, "delayed", (json_int_t)fc->delayed, "reordered",
                     (json_int_t)fc->reordered, "corrupted", (json_int_t)fc->corrupted, "replayed",
                     (json_int_t)fc->replayed, "stalled", (json_int_t)fc->stalled, "killed",
                     (json_int_t)fc->killed);
}

static int64_t sim_clock(void *ctx)
{
    return ((const mem_link *)ctx)->now_ns;
}

run_bus_cfg run_bus_settings(const scn_scenario *s)
{
    return run_bus_settings_of(scn_ext_data(s, "bus"));
}

sb_bus *run_bus_apply_layout(const scn_scenario *s, sb_bus *b, char *err, size_t errlen)
{
    if (!b || !run_bus_settings(s).fd) return b;
    int nj = s->robot.links - 1;
    return sb_fd_layout(b, (uint8_t)(nj > SW_MAX_JOINTS ? SW_MAX_JOINTS : nj), err, errlen);
}

int run_bus_open(run_link *link, const scn_scenario *s, char *err, size_t errlen)
{
    memset(link, 0, sizeof *link);
    const char *spec[2] = { run_bus_faults(s, 0), run_bus_faults(s, 1) };
    const bool lossy = spec[0] || spec[1];
    mem_link *m = calloc(1, sizeof *m);
    if (!m || sb_mem_pair(&m->plant_end, &m->ctrl_end, lossy ? MEM_QUEUE_FAULTS : MEM_QUEUE)) {
        free(m);
        snprintf(err, errlen, "in-memory bus: out of memory");
        return -1;
    }
    /* frames stamped with the simulated time they are sent at (their receive time) */
    sb_mem_set_clock(m->plant_end, sim_clock, m);
    sb_mem_set_clock(m->ctrl_end, sim_clock, m);
    /* faults on the frames each end sends, on the simulation's clock (the same scenario
     * gives the same faults and the same bytes) */
    sb_bus **end[2] = { &m->plant_end, &m->ctrl_end };
    for (int e = 0; e < 2; e++) {
        if (!spec[e]) continue;
        *end[e] = sb_fault(*end[e], spec[e], err, errlen);
        if (!*end[e]) {
            sb_close(*end[1 - e]); /* sb_fault closed this one */
            free(m);
            return -1;
        }
        sb_fault_set_clock(*end[e], sim_clock, m);
    }
    m->lossy = lossy;
    m->rx_ns = -1;
    const bus_scn *bs = scn_ext_data(s, "bus");
    if (!lossy && !run_bus_settings(s).fd && !(bs && bs->frames)) {
        m->values = true;
        for (int e = 0; e < 2; e++) {
            m->tx_by_id[e] = calloc(0x800, sizeof(uint64_t));
            if (!m->tx_by_id[e]) {
                free(m->tx_by_id[0]);
                sb_close(m->plant_end);
                sb_close(m->ctrl_end);
                free(m);
                snprintf(err, errlen, "in-memory bus: out of memory");
                return -1;
            }
        }
    }
    if (run_bus_settings(s).fd) {
        /* the CAN FD layout on both ends (each owns its end from here) */
        m->plant_end = run_bus_apply_layout(s, m->plant_end, err, errlen);
        m->ctrl_end = run_bus_apply_layout(s, m->ctrl_end, err, errlen);
        if (!m->plant_end || !m->ctrl_end) {
            sb_close(m->plant_end);
            sb_close(m->ctrl_end);
            free(m);
            return -1;
        }
    }
    double tc = s->timing.control_period;
    long every = lround(0.1 / tc); /* commands repeated at 10 Hz */
    sp_nodes_init(&m->nodes, s->robot.links, every < 1 ? 1 : every);
    sc_host_init(&m->cs, s->robot.links, tc);
    link->name = "inmem-can";
    link->self = m;
    link->to_ctrl = to_ctrl;
    link->to_plant = to_plant;
    link->summary = summary;
    return 0;
}

void run_bus_close(run_link *link)
{
    mem_link *m = link->self;
    if (!m) return;
    sb_close(m->plant_end);
    sb_close(m->ctrl_end);
    free(m->tx_by_id[0]);
    free(m->tx_by_id[1]);
    free(m);
    link->self = NULL;
}

const uint64_t *run_bus_counts(const run_link *link, int ctrl_end)
{
    const mem_link *m = link->self;
    if (m->values) return m->tx_by_id[ctrl_end ? 1 : 0];
    return sb_get_stats(ctrl_end ? m->ctrl_end : m->plant_end)->tx_by_id;
}
