/* sc_super.h: supervision: input freshness, timeouts and the mode machine.
 *
 * Clock: the controller's free-running uint32 microsecond counter (wraps every
 * 71.6 min).  Ages are computed as (uint32_t)(now - then), which is right across
 * the wrap for any age below 2^32 us; an input is marked stale the first period its
 * age exceeds the timeout and stays stale until a new sample arrives, so an age
 * that would wrap after 71 min is never mistaken for a fresh one.
 *
 * Modes:
 *   IDLE      -> RUNNING   on start (held or new) when every input is valid;
 *   RUNNING   -> SAFE_STOP on stop or any timeout;
 *   SAFE_STOP -> RUNNING   on a new start request (rising edge) once the ramp has
 *                reached 0 and every input is valid again: a robot stopped by a fault
 *                never restarts by itself when the fault clears.
 * Gait amplitude scale s: 0 in IDLE; ramps 0 -> 1 over start_ramp on entering
 * RUNNING; ramps down to 0 over stop_ramp in SAFE_STOP. */
#ifndef SC_SUPER_H
#define SC_SUPER_H

#include <stdbool.h>
#include <stdint.h>
#include "sc_config.h"
#include "sc_types.h"

typedef struct {
    uint32_t sensor_timeout_us; /* joint, IMU and velocity inputs                */
    uint32_t cmd_timeout_us;    /* navigation command                            */
    float up_step;              /* s increment per period (1 = at once)          */
    float down_step;            /* s decrement per period (1 = at once)          */
    float period;               /* Tc, s                                         */
    uint32_t t_joint[SC_MAX_JOINTS]; /* last arrival of each joint, us           */
    uint32_t t_imu, t_vel, t_cmd;    /* last arrival of the others, us           */
    uint64_t joints_valid;      /* bit j: joint j arrived and is not stale       */
    uint32_t valid;             /* SC_IN_* bits: arrived and not stale           */
    float scale;                /* gait amplitude scale s, 0..1                  */
    float scale_rate;           /* ds/dt in this period, 1/s                     */
    sc_mode mode;
    bool start_last;            /* start request of the previous period          */
    uint8_t n_joints;
} sc_super;

/* Timeouts in s (> 0, checked by sc_init), ramps in s (0 = step). */
void sc_super_init(sc_super *s, uint8_t n_joints, float period, float sensor_timeout,
                   float cmd_timeout, float start_ramp, float stop_ramp);
void sc_super_reset(sc_super *s);
/* Record accepted inputs (bits as in sc_input) arriving at their receive times
 * t_joint[j] and t_in[0..2] (IMU, velocity, command, as sc_input's t_rx_*), or at now
 * where the array is NULL.  A receive time after now has an age beyond any timeout (the
 * modular difference): it is stale at once. */
void sc_super_arrive(sc_super *s, uint32_t now, uint64_t joints, uint32_t fresh,
                     const uint32_t *t_joint, const uint32_t *t_in);
/* Expire stale inputs at time now; returns SC_FAULT_*_TIMEOUT bits. */
uint32_t sc_super_check(sc_super *s, uint32_t now);
/* true when every joint of the robot is valid. */
bool sc_super_joints_ok(const sc_super *s);
/* Mode transitions and the ramp for this period, given the timeout faults. */
sc_mode sc_super_update(sc_super *s, bool start, bool stop, uint32_t timeout_faults);

#endif
