/* sw_busload.h: frames per second and worst-case load of the protocol (docs/wire.md,
 * "Bus load") for a control rate, a link count and a bit rate: the one computation
 * snake-busload prints and every program that puts a configuration on a bus checks
 * (snake-sim --bus, snake-ctrl --bus, snake-run's in-memory bus).
 *
 * Worst-case length of a classic CAN frame with an 11-bit identifier and n data bytes,
 * with bit stuffing (Davis et al., "Controller Area Network (CAN) schedulability
 * analysis", 2007): 8n + 47 + floor((34 + 8n - 1) / 4) bits.
 * A CAN FD frame (11-bit identifier, bit-rate switch, n data bytes) takes a bits at the
 * arbitration rate and d bits at the data rate, worst case (docs/wire.md, "CAN FD"):
 *   a = 17 (SOF .. BRS) + 4 (stuff bits among them) + 13 (CRC delimiter, ACK, ACK
 *       delimiter, EOF, intermission) = 34,
 *   d = 5 (ESI, DLC) + 8n + floor((22 + 8n - 1) / 4) - 4 (the other dynamic stuff bits)
 *       + 27 (stuff count and CRC-17 with their fixed stuff bits, n <= 16) or 32 (CRC-21).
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
#define SW_BUSLOAD_FD_DATA_BITRATE 5e6 /* CAN FD data-phase bit rate, bit/s        */
#define SW_BUSLOAD_MAX_ROWS 12

typedef struct {
    double rate;      /* control rate, Hz (> 0)                                    */
    int links;        /* N, joints N - 1 (2 .. SW_MAX_JOINTS + 1)                  */
    double bitrate;   /* bit/s (> 0)                                               */
    double nav_hz;    /* NAV_CMD frames per second on the bus (0: none)            */
    int telemetry;    /* the controller's telemetry frames every period            */
    int fd;           /* 1: the CAN FD layout (sw_fd.h), bitrate the arbitration rate */
    double data_bitrate; /* FD data-phase bit/s (fd only; 0: SW_BUSLOAD_FD_DATA_BITRATE) */
} sw_busload_cfg;

typedef struct {
    char name[24];
    unsigned id;      /* first identifier                                           */
    int ids;          /* identifiers of this type (joints, torque groups)           */
    int dlc;
    double hz;        /* frames per second per identifier                           */
    int worst_bits;   /* worst-case frame length with stuffing (FD: both phases)     */
    int arb_bits;     /* FD: of them at the arbitration rate (classic: all)         */
    double worst_s;   /* worst-case time on the bus of one frame, s                 */
} sw_busload_row;

typedef struct {
    sw_busload_row rows[SW_BUSLOAD_MAX_ROWS];
    int n_rows;
    double frames_per_s, bits_per_s; /* FD: bits_per_s = load x bitrate            */
    double load;      /* busy time per second: sum of frames/s x worst_s            */
} sw_busload_report;

/* Worst-case bits of a classic frame with dlc data bytes (formula above). */
int sw_busload_worst_bits(int dlc);
/* Worst-case bits of a CAN FD frame with len data bytes: the total, *arb of them at the
 * arbitration rate (formula above). */
int sw_busload_fd_worst_bits(int len, int *arb);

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
