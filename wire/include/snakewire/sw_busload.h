/* sw_busload.h: frames per second and worst-case load of the protocol (docs/wire.md,
 * "Bus load") for a control rate, a link count and a bit rate: the one computation
 * snake-busload prints and every program that puts a configuration on a bus checks
 * (snake-sim --bus, snake-ctrl --bus, snake-run's in-memory bus).
 *
 * Worst-case length of a classic CAN frame with an 11-bit identifier and n data bytes,
 * with bit stuffing (Davis et al., "Controller Area Network (CAN) schedulability
 * analysis", 2007): 8n + 47 + floor((34 + 8n - 1) / 4) bits.
 * Host-side (double precision, stdio for the message): built into the host library
 * only, not into the MCU image. */
#ifndef SW_BUSLOAD_H
#define SW_BUSLOAD_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SW_BUSLOAD_LIMIT 0.70      /* design limit: worst-case load <= 70 % (docs/design.md) */
#define SW_BUSLOAD_BITRATE 1e6     /* classic CAN's top bit rate, bit/s                      */
#define SW_BUSLOAD_MAX_ROWS 12

typedef struct {
    double rate;      /* control rate, Hz (> 0)                                    */
    int links;        /* N, joints N - 1 (2 .. SW_MAX_JOINTS + 1)                  */
    double bitrate;   /* bit/s (> 0)                                               */
    double nav_hz;    /* NAV_CMD frames per second on the bus (0: none)            */
    int telemetry;    /* the controller's telemetry frames every period            */
} sw_busload_cfg;

typedef struct {
    char name[24];
    unsigned id;      /* first identifier                                           */
    int ids;          /* identifiers of this type (joints, torque groups)           */
    int dlc;
    double hz;        /* frames per second per identifier                           */
    int worst_bits;   /* worst-case frame length with stuffing                      */
} sw_busload_row;

typedef struct {
    sw_busload_row rows[SW_BUSLOAD_MAX_ROWS];
    int n_rows;
    double frames_per_s, bits_per_s;
    double load;      /* bits_per_s / bitrate                                       */
} sw_busload_report;

/* Worst-case bits of a classic frame with dlc data bytes (formula above). */
int sw_busload_worst_bits(int dlc);

/* The report for cfg.  Returns 0, or -1 for a configuration out of range. */
int sw_busload(const sw_busload_cfg *cfg, sw_busload_report *r);

/* A one-line verdict for a program to print: the load against limit and, when over,
 * what fits (the largest link count at this rate, the highest rate for these links).
 * Returns 1 when the load is over limit, 0 when it fits, -1 for a bad cfg. */
int sw_busload_check(const sw_busload_cfg *cfg, double limit, char *msg, size_t len);

#ifdef __cplusplus
}
#endif
#endif
