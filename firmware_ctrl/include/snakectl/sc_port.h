/* sc_port.h: the controller's side of the CAN bus.
 *
 * Turns received frames into the controller's sc_input (latest value of every signal,
 * presence bits for what arrived since the last period) and the controller's
 * sc_output into the frames it sends each period: torque commands, status (with the
 * step echo that lockstep runs wait for), the rejected-frame counters every
 * rejects_every periods, and optionally the telemetry frames that carry its internal
 * signals to the logger.  Portable C99 like the codec; the caller owns the struct.
 */
#ifndef SC_PORT_H
#define SC_PORT_H

#include "snakectl/controller.h"
#include "snakewire/sw_wire.h"

/* Frames one period can need: torque groups + status + rejects + telemetry. */
#define SC_PORT_MAX_TX (SW_MAX_TORQUE_GROUPS + 2 + SW_TEL_PHI_REF + SW_MAX_JOINTS)

typedef struct {
    uint8_t n_joints;
    sw_rx rx;
    sw_tx tx;
    sc_input in;          /* latest values; fresh bits since the last sc_port_input */
    int32_t yaw_count;    /* unwrapped IMU yaw, counts of SW_RES_YAW                */
    uint16_t yaw_raw;     /* last raw yaw                                           */
    bool yaw_seen;
    bool sync_seen;       /* a SYNC arrived since the last sc_port_input            */
    bool ended;           /* a SYNC with the end flag arrived: the plant has stopped */
    uint16_t sync_step;   /* its step                                               */
    bool sync_have;       /* a SYNC step sequence is established                    */
    uint16_t sync_last;   /* step of the last accepted SYNC                          */
    uint16_t sync_cand;   /* resync: step of the last out-of-window SYNC             */
    uint8_t sync_cand_n;  /* resync: in-sequence out-of-window SYNCs so far          */
    bool repeat;          /* a SYNC repeated its step (fresh counter): the plant asks
                             for the answer again (sc_host_rx reports it)            */
    uint32_t faults_last; /* o->faults of the last sc_port_output                    */
    bool nav_seen;        /* at least one NAV_CMD ever                              */
    uint16_t period_count;/* periods sent, for the rejects frame decimation          */
    bool rx_stamp;        /* the frame given to sc_port_rx was received at rx_t (below) */
    uint32_t rx_t;
    uint16_t rejects_every;
} sc_port;

/* n_links of the robot; rejects_every: periods between rejected-counter frames
 * (e.g. 50 at 500 Hz for 10 Hz; 0 = never). */
void sc_port_init(sc_port *p, uint8_t n_links, uint16_t rejects_every);

/* Steps a SYNC may advance over the last accepted one (lost SYNCs in between): a SYNC
 * 0 or more than this ahead, like one out of its counter window, is rejected (counted
 * with the counter rejects) and changes nothing; SW_COUNTER_RESYNC in-sequence ones
 * re-synchronise (a restarted plant).  A SYNC with the end flag is taken only 0..window
 * steps ahead of an established sequence (the step that will not come: the next, or
 * the last one cut short) and never resynchronises: a forged or stale end cannot stop
 * the controller. */
#define SC_PORT_SYNC_WINDOW 64u

/* A SYNC with the step of the last one (and a fresh counter) is the plant asking again
 * for the answer it has not had (lockstep repeat): not a new period, flagged in repeat.
 * A peer silent past its timeout is treated as new: on the period a command timeout
 * starts the NAV_CMD sequence is forgotten, on a sensor timeout every sequence (the
 * plant's sensors and SYNC, and what it relays), so that a restarted command source or plant is accepted from its first
 * frame (sw_rx_forget). */

/* The IMU frame's binary angle taken into the unwrapped yaw, in integer counts (exact:
 * every run that sees the same frames computes the same continuous yaw); the yaw in
 * rad.  sc_port_rx applies it to each accepted IMU frame (a host link that carries the
 * frames' values, snake-run's, to each period's yaw). */
static inline float sc_port_take_yaw(sc_port *p, uint16_t raw)
{
    if (!p->yaw_seen)
        p->yaw_count = (int16_t)raw;
    else
        p->yaw_count += (int16_t)(uint16_t)(raw - p->yaw_raw);
    p->yaw_raw = raw;
    p->yaw_seen = true;
    return (float)p->yaw_count * SW_RES_YAW;
}

/* One received frame: checked (sw_rx_accept) and applied.  Frames of other nodes'
 * outputs (torque, status, rejects, telemetry) are valid bus traffic and ignored. */
sw_result sc_port_rx(sc_port *p, const sw_frame *f);
/* A port whose transport stamps its frames sets rx_stamp and rx_t (the frame's receive
 * time, controller clock) around sc_port_rx (the host's sc_host_rx_at does): the signal
 * the frame sets carries that time to the supervisor (sc_input.t_rx_*, rx_stamped),
 * whose timeouts count from it.  A port stamps every frame or none (the input is stamped
 * as its last frame was); unstamped, a sample arrives at the period's time. */

/* The input for this period (latest values and fresh bits), then clears the bits. */
void sc_port_input(sc_port *p, sc_input *in);

/* Frames for this period into out[0..]: torques, status (step echo), rejects when due,
 * telemetry when telemetry is true (in is kept for
 * frames that may need the input; the commands in use come from o).  Returns the count. */
int sc_port_output(sc_port *p, const sc_output *o, const sc_input *in, uint16_t step,
                   bool telemetry, sw_frame *out);
/* The part of sc_port_output after the torque and telemetry frames: the port's fault
 * bookkeeping (a timeout that started forgets its sequences, above), the rejects frame
 * when due, the status last; the frames into out[0..], their count returned.  For a host
 * link that carries the torque frames' values (snake-run's) and sends the rest. */
int sc_port_output_tail(sc_port *p, const sc_output *o, uint16_t step, sw_frame *out);

#endif
