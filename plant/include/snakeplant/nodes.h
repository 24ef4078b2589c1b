/* nodes.h: the plant's bus nodes (joint modules, IMU, body-velocity sensor), plant side.
 *
 * On the robot each joint module reports its angle and rate in its own CAN frame and
 * applies the torque command addressed to it; the IMU and the velocity sensor send one
 * frame each.  sp_nodes packs what the plant's sensors read into exactly those frames
 * with the firmware's codec (wire/), then a SYNC frame stamped with the
 * step, and unpacks the controller's frames: torque commands (held by each joint until
 * the next, for at most the command watchdog's timeout: see sp_nodes_apply), status
 * (mode, faults, step echo) and telemetry (its internal signals for the log).  It also
 * plays the scenario's command schedule as NAV_CMD frames when no navigation host is on
 * the bus.  Every frame passes the full receive check; rejected frames are counted in
 * rx.n.  docs/wire.md has the frame table.
 */
#ifndef SNAKE_PLANT_NODES_H
#define SNAKE_PLANT_NODES_H

#include <stdbool.h>
#include <stdint.h>

#include "snakewire/sw_wire.h"

/* Frames one period of sensor output can take: joints + IMU + velocity + command + SYNC. */
#define SP_NODES_MAX_TX (SW_MAX_JOINTS + 4)

/* The joint nodes' command watchdog by default, in control periods: a joint whose last
 * torque command is this many periods old stops driving (zero torque), as a motor
 * driver's watchdog does when its master goes silent.  Three periods ride out a late or
 * lost command or two (the controller answers within one period when it keeps up) and
 * cut a stale torque after 6 ms at 500 Hz, long before it can swing a link far. */
#define SP_NODES_WATCHDOG_DEFAULT 3

typedef struct {
    int n_joints;
    sw_tx tx;                     /* alive counters of the plant's frames            */
    sw_rx rx;                     /* checks on the controller's frames               */
    double tau[SW_MAX_JOINTS];    /* torque each joint applies (held), N m           */
    uint64_t tau_fresh;           /* joints whose command arrived since sp_nodes_take */
    bool status_seen;             /* a CTRL_STATUS arrived since sp_nodes_take       */
    uint8_t mode, faults;         /* from the last CTRL_STATUS                       */
    uint16_t status_step;         /* its step echo                                   */
    float telem[SW_TEL_PHI_REF + SW_MAX_JOINTS]; /* last telemetry values            */
    uint64_t telem_fresh[2];      /* bit per telemetry index since sp_nodes_take     */
    uint8_t rejects[5];           /* last CTRL_REJECTS: length, id, crc, counter, range */
    /* command source (scenario schedule as NAV_CMD) */
    long cmd_every;               /* periods between repeated commands               */
    long cmd_last;                /* period of the last command sent, -1 before      */
    float cmd_heading, cmd_speed; /* what it sent                                    */
    bool start_request;           /* send START with the next command (and make it due) */
    /* lockstep answer staging: with want_step >= 0 (the step awaited), torques and
     * telemetry are held until the CTRL_STATUS that closes them (the controller sends
     * it last) and taken only when its echo is want_step: a late or repeated answer of
     * another step never changes what the plant applies or logs.  An answer's frames
     * come in one order (torque groups, then telemetry by index, then the status), so a
     * frame that does not come after the last one staged starts another answer: what is
     * staged (an answer whose status was lost) is dropped first.  -1 (default): every
     * frame applies as it comes (real time). */
    long want_step;
    double stage_tau[SW_MAX_JOINTS];
    uint64_t stage_tau_fresh;
    float stage_telem[SW_TEL_PHI_REF + SW_MAX_JOINTS];
    uint64_t stage_telem_fresh[2];
    int stage_pos;                /* order of the last frame staged, -1: none        */
    /* command watchdog (sp_nodes_apply) */
    long wd_periods;              /* timeout in periods; 0: hold commands forever    */
    long tau_age[SW_MAX_JOINTS];  /* periods since the joint's last command          */
    uint64_t wd_had;              /* joints that have had a command                  */
    uint64_t wd_tripped;          /* joints stopped by the watchdog now              */
    long wd_trips;                /* times a joint was stopped (driving -> stopped)  */
    long wd_stopped;              /* joint-periods stopped (no command in time)      */
} sp_nodes;

/* n_links of the robot; cmd_every: periods between repeats of an unchanged command
 * (e.g. 50 at 500 Hz for 10 Hz).  The watchdog starts at SP_NODES_WATCHDOG_DEFAULT. */
void sp_nodes_init(sp_nodes *s, int n_links, long cmd_every);

/* The joints' command watchdog timeout in control periods (>= 1), or 0 to hold every
 * command until the next however old (no watchdog). */
void sp_nodes_set_watchdog(sp_nodes *s, long periods);

/* Drops the staged (lockstep) answer: nothing staged so far is taken. */
void sp_nodes_stage_clear(sp_nodes *s);

/* The yaw the IMU frame is packed from (sp_nodes_sense): imu_yaw less its whole turns,
 * in double before it becomes a float, so that a yaw of many turns keeps its resolution. */
float sp_nodes_imu_yaw(double imu_yaw);

/* Sensor frames for one period: JOINT_STATE_1..J (phi, phi_rate), IMU (yaw of the IMU
 * link, any angle: sent modulo 2 pi; its rate), BODY_VEL (vel, world), in that order.
 * Returns the count written to out. */
int sp_nodes_sense(sp_nodes *s, const double *phi, const double *phi_rate, double imu_yaw,
                   double imu_rate, const double vel[2], sw_frame *out);

/* NAV_CMD for period k when one is due: at the first call, when heading or speed
 * changed, every cmd_every periods, when start_request is set, and in lockstep
 * (want_step >= 0) every period while the controller reports idle (a lost START is
 * sent again at once).  The start flag goes
 * with the first command, with a requested one, and with every command while the
 * controller's last status says idle (a controller that restarted joins the run; one in
 * safe stop is never restarted this way).  Returns 0 or 1 frames. */
int sp_nodes_command(sp_nodes *s, long k, double heading, double speed, sw_frame *out);

/* The SYNC that closes period k's sensor frames; flagged SW_SYNC_FLAG_CMD when
 * sp_nodes_command sent a command for step k. */
void sp_nodes_sync(sp_nodes *s, long k, sw_frame *out);

/* One frame from the bus: checked and applied (torques, status, telemetry, rejects).
 * Frames the plant only observes (its own, navigation commands) are accepted and
 * ignored. */
sw_result sp_nodes_rx(sp_nodes *s, const sw_frame *f);

/* Forget the controller's frame sequences (torques, status, rejects, telemetry): its
 * next frames are accepted with any counter.  For a controller silent past its
 * timeout, which may come back restarted (sw_rx_forget).  sp_nodes_apply does it when
 * every joint's watchdog has tripped. */
void sp_nodes_forget_ctrl(sp_nodes *s);

/* True when every joint's torque, the status with step echo (k mod 2^16) and, when
 * want_telem, every telemetry index have arrived since the last sp_nodes_take. */
bool sp_nodes_complete(const sp_nodes *s, long k, bool want_telem);

/* Starts a new period: clears the arrival bits (values are held). */
void sp_nodes_take(sp_nodes *s);

/* The torques the joints apply over the period that starts, then sp_nodes_take.  A joint
 * whose command arrived since the last call applies it (age 0); one without a new command
 * holds its last for the periods after (age 1, 2, ...) while its age is below the
 * watchdog's timeout, and drives no torque from then until a new command arrives (each
 * such stop counts in wd_trips, each stopped joint-period in wd_stopped).  With a timeout
 * of T periods a command is thus applied for at most T periods.  Ages count periods of
 * the plant's own clock: in lockstep every period has its command, so the watchdog never
 * acts there. */
void sp_nodes_apply(sp_nodes *s, double *tau);

#endif
