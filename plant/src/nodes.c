/* nodes.c: the plant's joint nodes and sensors on the CAN bus (see nodes.h). */
#include "snakeplant/nodes.h"

#include <math.h>
#include <string.h>

void sp_nodes_init(sp_nodes *s, int n_links, long cmd_every)
{
    memset(s, 0, sizeof *s);
    s->n_joints = n_links - 1;
    if (s->n_joints > SW_MAX_JOINTS) s->n_joints = SW_MAX_JOINTS;
    if (s->n_joints < 0) s->n_joints = 0;
    sw_tx_init(&s->tx);
    sw_rx_init(&s->rx);
    s->cmd_every = cmd_every > 0 ? cmd_every : 1;
    s->cmd_last = -1;
    s->want_step = -1;
    s->stage_pos = -1;
    sp_nodes_set_watchdog(s, SP_NODES_WATCHDOG_DEFAULT);
}

void sp_nodes_set_watchdog(sp_nodes *s, long periods)
{
    s->wd_periods = periods > 0 ? periods : 0;
}

void sp_nodes_stage_clear(sp_nodes *s)
{
    s->stage_tau_fresh = 0;
    s->stage_telem_fresh[0] = s->stage_telem_fresh[1] = 0;
    s->stage_pos = -1;
}

/* Stages a frame at order position pos of an answer (sp_nodes.h, want_step): one that
 * does not come after the last staged begins another answer. */
static void stage_at(sp_nodes *s, int pos)
{
    if (pos <= s->stage_pos) sp_nodes_stage_clear(s);
    s->stage_pos = pos;
}

float sp_nodes_imu_yaw(double imu_yaw)
{
    /* The IMU frame carries yaw modulo 2 pi; wrap in double first so that a yaw of many
     * turns keeps its resolution when it becomes a float. */
    const double two_pi = 6.283185307179586;
    const double turns = imu_yaw / two_pi;
    /* NaN, an infinity, or more turns than a long holds (no conversion for them): as it
     * is; the frame's count is 0 for each (sw_pack_imu) */
    if (!(fabs(turns) < 9.2e18)) return (float)imu_yaw;
    return (float)(imu_yaw - two_pi * (double)(long)turns);
}

int sp_nodes_sense(sp_nodes *s, const double *phi, const double *phi_rate, double imu_yaw,
                   double imu_rate, const double vel[2], sw_frame *out)
{
    int n = 0;
    for (int j = 0; j < s->n_joints; j++)
        sw_pack_joint(&s->tx, &out[n++], (uint8_t)j, (float)phi[j], (float)phi_rate[j]);
    sw_pack_imu(&s->tx, &out[n++], sp_nodes_imu_yaw(imu_yaw), (float)imu_rate);
    sw_pack_body_vel(&s->tx, &out[n++], (float)vel[0], (float)vel[1]);
    return n;
}

int sp_nodes_command(sp_nodes *s, long k, double heading, double speed, sw_frame *out)
{
    float h = (float)heading, v = (float)speed;
    bool due = s->cmd_last < 0 || h != s->cmd_heading || v != s->cmd_speed ||
               k - s->cmd_last >= s->cmd_every || s->start_request ||
               (s->want_step >= 0 && s->mode == 0u); /* lockstep: until it runs */
    if (!due) return 0;
    const bool start = s->cmd_last < 0 || s->start_request || s->mode == 0u;
    sw_pack_nav_cmd(&s->tx, out, h, v, start ? SW_NAV_FLAG_START : 0);
    s->start_request = false;
    s->cmd_last = k;
    s->cmd_heading = h;
    s->cmd_speed = v;
    return 1;
}

void sp_nodes_sync(sp_nodes *s, long k, sw_frame *out)
{
    /* flagged when this period's frames carry a command (sp_nodes_command of step k): a
     * lockstep controller that lost it waits for the repeat instead of running on the
     * previous one */
    sw_pack_sync_flags(&s->tx, out, (uint16_t)(k & 0xFFFF), s->cmd_last == k ? SW_SYNC_FLAG_CMD : 0u);
}

sw_result sp_nodes_rx(sp_nodes *s, const sw_frame *f)
{
    sw_msg m;
    sw_result r = sw_rx_accept(&s->rx, f, (uint8_t)s->n_joints, &m);
    if (r != SW_OK) return r;
    switch (m.type) {
    case SW_T_TORQUE: {
        const bool stage = s->want_step >= 0;
        if (stage) stage_at(s, m.index);
        for (int i = 0; i < m.u.torque.n; i++) {
            int j = m.index * SW_TORQUE_PER_FRAME + i;
            (stage ? s->stage_tau : s->tau)[j] = (double)m.u.torque.tau[i];
            *(stage ? &s->stage_tau_fresh : &s->tau_fresh) |= (uint64_t)1 << j;
        }
        break;
    }
    case SW_T_STATUS:
        s->mode = m.u.status.mode;
        s->faults = m.u.status.faults;
        if (s->want_step >= 0) {
            const bool ours = m.u.status.step == (uint16_t)(s->want_step & 0xFFFF);
            for (int j = 0; ours && j < s->n_joints; j++)
                if (s->stage_tau_fresh & ((uint64_t)1 << j)) s->tau[j] = s->stage_tau[j];
            for (int i = 0; ours && i < SW_TEL_PHI_REF + SW_MAX_JOINTS; i++)
                if (s->stage_telem_fresh[i / 64] & ((uint64_t)1 << (i % 64))) s->telem[i] = s->stage_telem[i];
            if (ours) {
                s->tau_fresh |= s->stage_tau_fresh;
                s->telem_fresh[0] |= s->stage_telem_fresh[0];
                s->telem_fresh[1] |= s->stage_telem_fresh[1];
            }
            sp_nodes_stage_clear(s);
            if (!ours && m.u.status.step != 0xFFFF) break; /* another step's answer */
        }
        s->status_seen = true;
        s->status_step = m.u.status.step;
        break;
    case SW_T_TELEM:
        if (s->want_step >= 0) {
            stage_at(s, sw_torque_groups((uint8_t)s->n_joints) + m.index);
            s->stage_telem[m.index] = m.u.telem.value;
            s->stage_telem_fresh[m.index / 64] |= (uint64_t)1 << (m.index % 64);
            break;
        }
        s->telem[m.index] = m.u.telem.value;
        s->telem_fresh[m.index / 64] |= (uint64_t)1 << (m.index % 64);
        break;
    case SW_T_REJECTS:
        s->rejects[0] = m.u.rejects.length;
        s->rejects[1] = m.u.rejects.unknown_id;
        s->rejects[2] = m.u.rejects.crc;
        s->rejects[3] = m.u.rejects.counter;
        s->rejects[4] = m.u.rejects.range;
        break;
    default:
        break;
    }
    return SW_OK;
}

static bool all_bits(const uint64_t *w, int n)
{
    for (int i = 0; i < n; i++)
        if (!(w[i / 64] & ((uint64_t)1 << (i % 64)))) return false;
    return true;
}

void sp_nodes_forget_ctrl(sp_nodes *s)
{
    for (int g = 0; g < sw_torque_groups((uint8_t)s->n_joints); g++)
        sw_rx_forget(&s->rx, (uint16_t)(SW_ID_TORQUE_BASE + g));
    sw_rx_forget(&s->rx, SW_ID_STATUS);
    sw_rx_forget(&s->rx, SW_ID_REJECTS);
    sw_rx_forget(&s->rx, SW_ID_TELEM);
}

bool sp_nodes_complete(const sp_nodes *s, long k, bool want_telem)
{
    if (!s->status_seen || s->status_step != (uint16_t)(k & 0xFFFF)) return false;
    if (!all_bits(&s->tau_fresh, s->n_joints)) return false;
    return !want_telem || all_bits(s->telem_fresh, SW_TEL_COUNT(s->n_joints));
}

void sp_nodes_take(sp_nodes *s)
{
    s->tau_fresh = 0;
    s->status_seen = false;
    s->telem_fresh[0] = s->telem_fresh[1] = 0;
}

void sp_nodes_apply(sp_nodes *s, double *tau)
{
    const uint64_t tripped_before = s->wd_tripped;
    for (int j = 0; j < s->n_joints; j++) {
        const uint64_t bit = (uint64_t)1 << j;
        if (s->tau_fresh & bit) {
            s->tau_age[j] = 0;
            s->wd_had |= bit;
        } else if (s->tau_age[j] < s->wd_periods) {
            s->tau_age[j]++;
        }
        /* (before its first command a joint's torque is zero anyway) */
        const bool drive = s->wd_periods == 0 || s->tau_age[j] < s->wd_periods;
        tau[j] = drive ? s->tau[j] : 0.0;
        if (drive) {
            s->wd_tripped &= ~bit;
        } else if (s->wd_had & bit) {
            s->wd_stopped++;
            if (!(s->wd_tripped & bit)) s->wd_trips++;
            s->wd_tripped |= bit;
        }
    }
    /* every joint stopped now: the controller is silent past the watchdog, and may come
     * back restarted (new counters) */
    const uint64_t all = s->n_joints >= 64 ? ~(uint64_t)0 : (((uint64_t)1 << s->n_joints) - 1u);
    if (s->n_joints > 0 && (s->wd_tripped & all) == all && (tripped_before & all) != all)
        sp_nodes_forget_ctrl(s);
    sp_nodes_take(s);
}
