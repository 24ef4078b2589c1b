/* bus_link.c: the in-memory CAN bus link of snake-run (see bus_link.h). */
#include "bus_link.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "snakeplant/nodes.h"
#include "snakebus/sb_bus.h"
#include "snakectl/sc_host.h"

#define MEM_QUEUE 1024 /* frames each way; one period needs fewer than 100 */

typedef struct {
    sb_bus *plant_end, *ctrl_end;
    sp_nodes nodes;
    sc_host cs;
    sc_input in; /* the input the controller was given this period */
} mem_link;

static int drain_to_ctrl(mem_link *m, long period, char *err, size_t errlen)
{
    sw_frame f;
    int synced = 0;
    while (sb_recv(m->ctrl_end, &f, 0) == 1)
        synced |= sc_host_rx(&m->cs, &f, NULL) == 1;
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
    sw_frame f[SP_NODES_MAX_TX];
    int n = sp_nodes_sense(&m->nodes, s->phi, s->phi_rate, s->imu_yaw, s->imu_rate, s->vel, f);
    n += sp_nodes_command(&m->nodes, period, hc, vc, &f[n]);
    sp_nodes_sync(&m->nodes, period, &f[n++]);
    for (int i = 0; i < n; i++)
        if (sb_send(m->plant_end, &f[i])) {
            snprintf(err, errlen, "%s", sb_error(m->plant_end));
            return -1;
        }
    if (drain_to_ctrl(m, period, err, errlen)) return -1;
    sc_host_input(&m->cs, in);
    m->in = *in;
    return 0;
}

static int to_plant(void *self, const sc_output *out, int nj, long period, double *tau,
                    char *err, size_t errlen)
{
    mem_link *m = self;
    sw_frame f[SC_PORT_MAX_TX];
    int n = sc_host_output(&m->cs, out, &m->in, false, f);
    for (int i = 0; i < n; i++)
        if (sb_send(m->ctrl_end, &f[i])) {
            snprintf(err, errlen, "%s", sb_error(m->ctrl_end));
            return -1;
        }
    sw_frame g;
    while (sb_recv(m->plant_end, &g, 0) == 1) sp_nodes_rx(&m->nodes, &g);
    if (!sp_nodes_complete(&m->nodes, period, false)) {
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

static json_t *summary(void *self)
{
    mem_link *m = self;
    json_t *tx = json_object();
    sb_bus *ends[2] = { m->plant_end, m->ctrl_end };
    for (int e = 0; e < 2; e++)
        run_bus_tx_by_id_json(tx, sb_get_stats(ends[e])->tx_by_id);
    return json_pack("{ss so so so}", "transport", "mem", "frames_by_id", tx, "ctrl_rx",
                     run_bus_counts_json(&m->cs.port.rx.n), "plant_rx", run_bus_counts_json(&m->nodes.rx.n));
}

int run_bus_open(run_link *link, const scn_scenario *s, char *err, size_t errlen)
{
    memset(link, 0, sizeof *link);
    mem_link *m = calloc(1, sizeof *m);
    if (!m || sb_mem_pair(&m->plant_end, &m->ctrl_end, MEM_QUEUE)) {
        free(m);
        snprintf(err, errlen, "in-memory bus: out of memory");
        return -1;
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
    free(m);
    link->self = NULL;
}

const uint64_t *run_bus_counts(const run_link *link, int ctrl_end)
{
    const mem_link *m = link->self;
    return sb_get_stats(ctrl_end ? m->ctrl_end : m->plant_end)->tx_by_id;
}
