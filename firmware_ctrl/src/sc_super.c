/* sc_super.c: input timeouts on a wrapping microsecond clock, and the modes. */
#include "snakectl/sc_super.h"

#include <stddef.h>

static uint32_t seconds_to_us(float s)
{
    /* s is checked by sc_init to lie in (0, 1000]: fits uint32 with margin. */
    return (uint32_t)(s * 1.0e6f + 0.5f);
}

static float ramp_step(float period, float ramp)
{
    return ramp > period ? period / ramp : 1.0f;
}

void sc_super_init(sc_super *s, uint8_t n_joints, float period, float sensor_timeout,
                   float cmd_timeout, float start_ramp, float stop_ramp)
{
    s->sensor_timeout_us = seconds_to_us(sensor_timeout);
    s->cmd_timeout_us = seconds_to_us(cmd_timeout);
    s->up_step = ramp_step(period, start_ramp);
    s->down_step = ramp_step(period, stop_ramp);
    s->period = period;
    s->n_joints = n_joints;
    sc_super_reset(s);
}

void sc_super_reset(sc_super *s)
{
    for (int j = 0; j < SC_MAX_JOINTS; j++) s->t_joint[j] = 0u;
    s->t_imu = s->t_vel = s->t_cmd = 0u;
    s->joints_valid = 0u;
    s->valid = 0u;
    s->scale = 0.0f;
    s->scale_rate = 0.0f;
    s->mode = SC_MODE_IDLE;
    s->start_last = false;
}

static uint64_t all_joints(const sc_super *s)
{
    return s->n_joints >= 64 ? ~(uint64_t)0 : (((uint64_t)1 << s->n_joints) - 1u);
}

void sc_super_arrive(sc_super *s, uint32_t now, uint64_t joints, uint32_t fresh,
                     const uint32_t *t_joint, const uint32_t *t_in)
{
    joints &= all_joints(s);
    for (int j = 0; j < s->n_joints; j++) {
        if ((joints & ((uint64_t)1 << j)) != 0u) {
            s->t_joint[j] = (t_joint != NULL) ? t_joint[j] : now;
        }
    }
    s->joints_valid |= joints;
    const bool st = t_in != NULL;
    if ((fresh & SC_IN_IMU) != 0u) {
        s->t_imu = st ? t_in[0] : now;
    }
    if ((fresh & SC_IN_VEL) != 0u) {
        s->t_vel = st ? t_in[1] : now;
    }
    if ((fresh & SC_IN_CMD) != 0u) {
        s->t_cmd = st ? t_in[2] : now;
    }
    s->valid |= fresh & (SC_IN_IMU | SC_IN_VEL | SC_IN_CMD);
}

/* Age of a sample: modular difference, right across the 2^32 us wrap. */
static bool expired(uint32_t now, uint32_t then, uint32_t timeout)
{
    return (uint32_t)(now - then) > timeout;
}

uint32_t sc_super_check(sc_super *s, uint32_t now)
{
    uint32_t f = 0u;
    for (int j = 0; j < s->n_joints; j++) {
        const uint64_t bit = (uint64_t)1 << j;
        if ((s->joints_valid & bit) && expired(now, s->t_joint[j], s->sensor_timeout_us))
            s->joints_valid &= ~bit;
    }
    if ((s->valid & SC_IN_IMU) && expired(now, s->t_imu, s->sensor_timeout_us)) s->valid &= ~SC_IN_IMU;
    if ((s->valid & SC_IN_VEL) && expired(now, s->t_vel, s->sensor_timeout_us)) s->valid &= ~SC_IN_VEL;
    if ((s->valid & SC_IN_CMD) && expired(now, s->t_cmd, s->cmd_timeout_us)) s->valid &= ~SC_IN_CMD;
    /* Never seen counts as stale too. */
    if (!sc_super_joints_ok(s)) f |= SC_FAULT_SENSOR_TIMEOUT | SC_FAULT_JOINT_TIMEOUT;
    if ((s->valid & (SC_IN_IMU | SC_IN_VEL)) != (SC_IN_IMU | SC_IN_VEL)) f |= SC_FAULT_SENSOR_TIMEOUT;
    if (!(s->valid & SC_IN_CMD)) f |= SC_FAULT_CMD_TIMEOUT;
    return f;
}

bool sc_super_joints_ok(const sc_super *s)
{
    const uint64_t all = all_joints(s);
    return (s->joints_valid & all) == all;
}

sc_mode sc_super_update(sc_super *s, bool start, bool stop, uint32_t timeout_faults)
{
    const bool ok = (timeout_faults & (SC_FAULT_SENSOR_TIMEOUT | SC_FAULT_CMD_TIMEOUT)) == 0u;
    const bool start_edge = start && !s->start_last;
    s->start_last = start;
    const float before = s->scale;

    switch (s->mode) {
    case SC_MODE_IDLE:
        if (start && !stop && ok) s->mode = SC_MODE_RUNNING;
        break;
    case SC_MODE_RUNNING:
        if (stop || !ok) s->mode = SC_MODE_SAFE_STOP;
        break;
    case SC_MODE_SAFE_STOP:
        if (start_edge && !stop && ok && s->scale <= 0.0f) s->mode = SC_MODE_RUNNING;
        break;
    }

    float step = 1.0f;
    if (s->mode == SC_MODE_RUNNING) {
        step = s->up_step;
        s->scale += step;
        /* Snap the last half step: the ramp takes round(ramp / Tc) periods exactly,
         * whatever the float rounding of the sum. */
        if (s->scale > 1.0f - 0.5f * step) s->scale = 1.0f;
    } else if (s->mode == SC_MODE_SAFE_STOP) {
        step = s->down_step;
        s->scale -= step;
        if (s->scale < 0.5f * step) s->scale = 0.0f;
    } else {
        s->scale = 0.0f;
    }
    /* Feed the ramp's rate forward only for a true ramp: a jump (no ramp) has no
     * finite rate, and 1/Tc would only saturate the drives for one period. */
    s->scale_rate = step < 1.0f ? (s->scale - before) / s->period : 0.0f;
    return s->mode;
}
