/* controller.h: the snake robot controller, as flashed on the robot's MCU.
 *
 * C99, float32, no heap, no stdio, no mutable globals: the caller owns sc_ctrl.
 * One step per control period: a plain input struct in, a plain output struct out.
 * Layers (paper section III): gait generator (eq. 7, phase integrated), inner PD
 * joint control (eq. 9), outer heading (eq. 5) and velocity (eq. 6) laws,
 * estimation from sensor inputs, supervision (modes, timeouts, limits).
 * Units: SI and radians.
 */
#ifndef SC_CONTROLLER_H
#define SC_CONTROLLER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "sc_config.h"

#include "sc_types.h" /* sc_status, sc_law, sc_mode, SC_IN_*, SC_FAULT_* */

/* Runtime parameters, checked by sc_init. */
typedef struct {
    uint8_t n_links;      /* N, 2..SC_MAX_LINKS                                  */
    uint8_t imu_link;     /* 1-based link carrying the IMU (yaw = its theta)     */
    float period;         /* control period Tc, s (> 0)                          */
    /* gait, eq. 7 */
    float alpha;          /* amplitude, rad                                      */
    float beta;           /* phase shift between joints, rad                     */
    float omega0;         /* base angular frequency, rad/s                       */
    float omega_min, omega_max; /* limits on omega_c, rad/s                      */
    float gamma_max;      /* |gamma_c| limit, rad                                */
    /* inner layer, eq. 9 */
    float kp, kd;         /* N m/rad, N m s/rad                                  */
    float tau_max;        /* |tau| saturation, N m                               */
    /* outer layer, eqs. 5 and 6 */
    float k_gamma;        /* heading gain (rad of gamma per rad of error)        */
    float k_omega;        /* velocity gain, s/m                                  */
    sc_law heading_law, speed_law;
    float ki_gamma;       /* PI heading integral gain, 1/s (SC_LAW_PI)           */
    float ki_omega;       /* PI speed integral gain, 1/m   (SC_LAW_PI)           */
    /* estimation */
    float vel_filter_tc;  /* first-order low-pass time constant on v_t, s (0 = none) */
    float heading_filter_tc; /* same on the heading estimate, s (0 = none)       */
    /* supervision */
    float sensor_timeout; /* s without joint/IMU/velocity data -> safe stop      */
    float cmd_timeout;    /* s without a navigation command -> safe stop         */
    float speed_cmd_max;  /* commanded speed limit, m/s                          */
    float phi_max;        /* |phi_d| limit (joint range), rad: alpha, gamma_max <= it */
    float start_ramp;     /* s to ramp the gait amplitude 0 -> 1 on start (0 = step)  */
    float stop_ramp;      /* s to ramp it 1 -> 0 in safe stop (0 = at once)           */
} sc_config;

/* What the controller receives each period (from its bus). */
typedef struct {
    uint32_t t_us;                  /* controller clock, microseconds (wraps)     */
    float phi[SC_MAX_JOINTS];       /* joint angles phi_i = theta_i - theta_i+1   */
    float phi_rate[SC_MAX_JOINTS];  /* their rates, rad/s                         */
    uint64_t joints_fresh;          /* bit j: joint j updated this period         */
    float imu_yaw;                  /* absolute angle of link imu_link, rad, wrapped
                                       to (-pi, pi] or continuous: both work      */
    float imu_rate;                 /* its rate, rad/s (checked for NaN only)     */
    float vel[2];                   /* body (centre-of-mass) velocity, world, m/s */
    float heading_cmd;              /* desired heading theta_d, rad               */
    float speed_cmd;                /* desired forward speed v_d, m/s             */
    uint32_t fresh;                 /* SC_IN_* bits                               */
    /* When rx_stamped: the receive times of the fresh samples (controller clock, us),
     * joint j's in t_rx_joint[j], the IMU's, velocity's and command's in t_rx_in[0..2],
     * none after t_us (such a sample is stale).  The sensor and command timeouts count from them
     * (sc_super.h); without rx_stamped every fresh sample arrived at t_us. */
    uint32_t t_rx_joint[SC_MAX_JOINTS];
    uint32_t t_rx_in[3];            /* SC_IN_IMU, SC_IN_VEL, SC_IN_CMD             */
    bool rx_stamped;
    bool start;                     /* request IDLE -> RUNNING (may be held); from
                                       SAFE_STOP only a new request (false -> true)
                                       once the ramp-down has ended (sc_super.h)  */
    bool stop;                      /* request -> SAFE_STOP (wins over start)     */
} sc_input;

/* What the controller sends each period, with its internal signals for logging. */
typedef struct {
    float tau[SC_MAX_JOINTS];       /* joint torque commands, N m                 */
    float phi_ref[SC_MAX_JOINTS];   /* reference joint angles, rad                */
    float phi_rate_ref[SC_MAX_JOINTS];
    float heading;                  /* estimated heading theta_bar, rad (continuous) */
    float speed;                    /* estimated forward speed v_t, m/s           */
    float gamma_c;                  /* gait bias, rad                             */
    float omega_c;                  /* gait frequency, rad/s                      */
    sc_mode mode;
    uint32_t faults;                /* SC_FAULT_* bits                            */
    float heading_cmd;              /* heading command in use, rad                */
    float speed_cmd;                /* speed command in use (after limits), m/s   */
    float heading_err;              /* wrap(heading_cmd - heading), rad, (-pi, pi] */
    float gait_scale;               /* amplitude ramp 0..1 (1 when running)       */
} sc_output;

/* Safe stop's torque bound: in SC_MODE_SAFE_STOP every |tau_j| <= s * SC_STOP_TAU_FRACTION
 * * tau_max, s the ramp 1 -> 0 over stop_ramp; at s = 0 the drives are off (tau = 0, as a
 * drive's safe torque off), whatever the inputs.  docs/controller.md, "Safe stop". */
#define SC_STOP_TAU_FRACTION 0.25f

/* The paper's parameters for an n-link robot (docs/design.md, "The paper's parameters"). */
void sc_config_default(sc_config *cfg, uint8_t n_links);

/* The controller instance: configuration, derived values and the state of every
 * module, inline.  Owned by the caller (static, stack or a struct of its own).
 * Its fields are defined in sc_ctrl.h from the module structs; treat them as private. */
typedef struct sc_ctrl sc_ctrl;

/* sc_init (below, inline): validates cfg (NaN, negative gains or periods, N beyond
 * SC_MAX_LINKS are refused) and starts the instance in SC_MODE_IDLE.  Nothing is changed
 * on error.  It passes the caller's view of the layout (SC_MAX_LINKS and the sizes of
 * sc_ctrl, sc_input, sc_output, sc_config, as compiled into the caller) to
 * sc_init_layout, which compares it with the library's own and returns SC_ERR_LAYOUT,
 * touching nothing, when they differ: a program built with another SC_MAX_LINKS than
 * the library is refused instead of running on misread structs. */
sc_status sc_init_layout(sc_ctrl *c, const sc_config *cfg, uint32_t links_ctrl,
                         uint32_t in_out, uint32_t cfg_size);
/* The words sc_init passes: (SC_MAX_LINKS << 16 | sizeof(sc_ctrl)),
 * (sizeof(sc_input) << 16 | sizeof(sc_output)), sizeof(sc_config). */
#define SC_LAYOUT_LINKS_CTRL ((((uint32_t)SC_MAX_LINKS) << 16) | ((uint32_t)sizeof(sc_ctrl)))
#define SC_LAYOUT_IN_OUT ((((uint32_t)sizeof(sc_input)) << 16) | ((uint32_t)sizeof(sc_output)))
/* Back to the state right after sc_init, keeping the configuration. */
void sc_reset(sc_ctrl *c);
/* One control period. */
void sc_step(sc_ctrl *c, const sc_input *in, sc_output *out);

#include "sc_ctrl.h" /* struct sc_ctrl, from the module headers */

static inline sc_status sc_init(sc_ctrl *c, const sc_config *cfg)
{
    return sc_init_layout(c, cfg, SC_LAYOUT_LINKS_CTRL, SC_LAYOUT_IN_OUT,
                          (uint32_t)sizeof(sc_config));
}

#endif
