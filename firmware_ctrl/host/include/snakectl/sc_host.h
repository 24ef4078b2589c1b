/* sc_host.h: the controller's end of one lockstep period, shared by snake-ctrl and
 * the in-process run (tools/run/bus_link.c) so that both compute the same inputs from
 * the same frames: the port (firmware_ctrl/src/sc_port.h) plus the plant step taken
 * from the SYNC frames (16-bit on the wire, unwrapped here) and the controller clock
 * derived from it exactly as the direct link does (t_us = round(k Tc 1e6) mod 2^32). */
#ifndef SC_HOST_H
#define SC_HOST_H

#include <stdbool.h>

#include "snakectl/sc_port.h"

typedef struct {
    sc_port port;
    double tc;        /* control period, s                          */
    long step;        /* plant step of the last SYNC (unwrapped)    */
    bool have_step;
    uint16_t last_raw;
    long syncs;       /* SYNC frames accepted                       */
    bool sync_gap;    /* the last accepted SYNC's counter skipped: a SYNC was lost
                         before it (its period's frames may be among the fresh) */
    bool have_ctr;
    uint8_t sync_ctr; /* alive counter of the last accepted SYNC    */
    bool sync_cmd;    /* the last accepted SYNC (new or repeated) says its period carried
                         a NAV_CMD (SW_SYNC_FLAG_CMD): sc_host_ready waits for it */
} sc_host;

void sc_host_init(sc_host *c, int n_links, double tc);
/* One received frame.  Returns 1 when it was an accepted SYNC of a new step (the
 * period's sensor frames are complete), 2 when it repeated the last step (the plant asks
 * for the answer again: send the last frames again, sc_host_resend), else 0; *res is
 * the receiver's verdict. */
int sc_host_rx(sc_host *c, const sw_frame *f, sw_result *res);
/* The same for a frame received at t_rx_us on the controller clock (the port's rx_stamp
 * and rx_t, sc_port.h: every frame of a port this way, or none). */
int sc_host_rx_at(sc_host *c, const sw_frame *f, uint32_t t_rx_us, sw_result *res);
/* Lockstep: whether every input of the current step is in: each joint's state, the IMU,
 * the body velocity, and the period's NAV_CMD when its SYNC says it carried one. */
bool sc_host_ready(const sc_host *c);
/* The controller input of the current step (t_us from the step). */
void sc_host_input(sc_host *c, sc_input *in);
/* The controller's frames for the current step (step echo = c->step). */
int sc_host_output(sc_host *c, const sc_output *o, const sc_input *in, bool telemetry,
                       sw_frame *out);
/* The frames of the last answer again, with fresh alive counters and CRCs (in place). */
void sc_host_resend(sc_host *c, sw_frame *f, int n);
/* Controller clock at step k. */
uint32_t sc_host_step_t_us(long k, double tc);

#endif
