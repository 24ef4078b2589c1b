/* sw_wire.h: the snake robot's CAN wire protocol (codec and receiver).
 *
 * Classic CAN, 11-bit identifiers, little-endian scaled integers.  Every frame is
 * protected AUTOSAR-E2E-profile-1 style:
 *   byte 0        CRC-8 SAE J1850 (docs/wire.md, "CRC"),
 *   byte 1 [3:0]  4-bit alive counter, one sequence per frame identifier,
 *   byte 1 [7:4]  frame-specific flags (0 unless the frame table says otherwise),
 *   bytes 2..     the signals.
 * The frame table, scalings and ranges are in docs/wire.md and snake.dbc.
 *
 * Portable C99: float32 only, no heap, no stdio, no libm; the caller owns every struct.
 * The same code packs and unpacks on both ends (controller MCU and plant joint nodes).
 */
#ifndef SW_WIRE_H
#define SW_WIRE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Frame identifiers (lower = higher bus priority). */
#define SW_ID_NAV_CMD     0x010u /* host -> ctrl: heading and speed command         */
#define SW_ID_SYNC        0x080u /* plant -> ctrl: end of sensor frames of step k   */
#define SW_ID_TORQUE_BASE 0x100u /* ctrl -> joints: + group g, joints 3g..3g+2      */
#define SW_ID_STATUS      0x180u /* ctrl -> all: mode, faults, step echo            */
#define SW_ID_REJECTS     0x190u /* ctrl -> all: rejected-frame counters (10 Hz)    */
#define SW_ID_IMU         0x200u /* IMU -> ctrl: yaw and yaw rate                   */
#define SW_ID_BODY_VEL    0x210u /* velocity sensor -> ctrl: vx, vy (world)         */
#define SW_ID_JOINT_BASE  0x300u /* joint node j -> ctrl: + j (0-based), angle, rate */
#define SW_ID_TELEM       0x700u /* ctrl -> logger: internal signals (lockstep log) */

#define SW_MAX_JOINTS       63  /* joints a bus can carry (IDs 0x300..0x33E)        */
#define SW_TORQUE_PER_FRAME 3
#define SW_MAX_TORQUE_GROUPS ((SW_MAX_JOINTS + SW_TORQUE_PER_FRAME - 1) / SW_TORQUE_PER_FRAME)

/* Data length codes. */
#define SW_DLC_NAV_CMD  6
#define SW_DLC_SYNC     4
#define SW_DLC_STATUS   6
#define SW_DLC_REJECTS  7
#define SW_DLC_IMU      6
#define SW_DLC_BODY_VEL 6
#define SW_DLC_JOINT    6
#define SW_DLC_TELEM    7
/* Torque frame of group g carries k = min(3, J - 3g) joints: DLC 2 + 2k. */

/* Resolutions (physical value of one raw count) and valid ranges (physical). */
#define SW_RES_ANGLE     1.0e-4f   /* joint angle, rad                        */
#define SW_MAX_ANGLE     3.1416f   /* |joint angle| valid limit, rad           */
#define SW_RES_RATE      1.0e-3f   /* joint rate and yaw rate, rad/s          */
#define SW_MAX_RATE      30.0f     /* |rate| valid limit, rad/s                */
#define SW_RES_YAW       9.58737992428526e-5f /* 2 pi / 65536 rad: yaw wraps   */
#define SW_RES_VEL       1.0e-4f   /* body velocity, m/s                      */
#define SW_MAX_VEL       3.0f      /* |vx|, |vy| valid limit, m/s              */
#define SW_RES_TORQUE    1.0e-4f   /* joint torque, N m                       */
#define SW_MAX_TORQUE    3.0f      /* |tau| valid limit, N m                   */
#define SW_RES_HEADING   1.0e-3f   /* commanded heading, rad (not wrapped)     */
#define SW_MAX_HEADING   32.0f     /* |heading| valid limit, rad               */
#define SW_RES_SPEED     1.0e-4f   /* commanded speed, m/s                    */
#define SW_MAX_SPEED     1.0f      /* speed valid range [0, 1] m/s            */
#define SW_MAX_MODE      2u        /* status mode 0 idle, 1 running, 2 safe stop */

/* SYNC flags (byte 1, bits 7:4). */
#define SW_SYNC_FLAG_END 0x1u      /* the plant's run is over: no step k follows */
#define SW_SYNC_FLAG_CMD 0x2u      /* the period's frames include a NAV_CMD (sent before
                                      the SYNC): a lockstep controller waits for it */

/* NAV_CMD flags (byte 1, bits 7:4). */
#define SW_NAV_FLAG_START 0x1u     /* request IDLE -> RUNNING */
#define SW_NAV_FLAG_STOP  0x2u     /* request SAFE_STOP       */

/* Telemetry signal indices (byte 2 of SW_ID_TELEM). */
enum {
    SW_TEL_HEADING = 0, SW_TEL_HEADING_CMD = 1, SW_TEL_SPEED = 2, SW_TEL_SPEED_CMD = 3,
    SW_TEL_GAMMA_C = 4, SW_TEL_OMEGA_C = 5, SW_TEL_PHI_REF = 6 /* + joint j */
};
#define SW_TEL_COUNT(n_joints) (SW_TEL_PHI_REF + (n_joints))

typedef struct {
    uint16_t id;     /* 11-bit identifier             */
    uint8_t dlc;     /* data length, 0..8             */
    uint8_t data[8];
} sw_frame;

/* Receiver verdict for one frame; SW_OK = accepted. */
typedef enum {
    SW_OK = 0,
    SW_REJ_UNKNOWN_ID = 1, /* identifier not in the frame table               */
    SW_REJ_LENGTH = 2,     /* DLC differs from the table                      */
    SW_REJ_CRC = 3,        /* CRC mismatch                                    */
    SW_REJ_COUNTER = 4,    /* alive counter repeated, late or out of window   */
    SW_REJ_RANGE = 5       /* a signal (or reserved bits) out of its range    */
} sw_result;
#define SW_NUM_RESULTS 6

typedef enum {
    SW_T_NAV_CMD, SW_T_SYNC, SW_T_TORQUE, SW_T_STATUS, SW_T_REJECTS,
    SW_T_IMU, SW_T_BODY_VEL, SW_T_JOINT, SW_T_TELEM
} sw_type;

/* Counter slots: one alive-counter sequence per identifier. */
#define SW_NUM_SLOTS (6 + SW_MAX_TORQUE_GROUPS + SW_MAX_JOINTS + 1)
#define SW_SLOT_SYNC 1 /* sw_slot(SW_ID_SYNC) */

/* A decoded frame, physical units. */
typedef struct {
    sw_type type;
    uint8_t index;   /* joint j, torque group g or telemetry signal, else 0 */
    uint8_t counter; /* alive counter of the frame                          */
    union {
        struct { float heading, speed; uint8_t flags; } nav;
        struct { uint16_t step; uint8_t flags; } sync;
        struct { float tau[SW_TORQUE_PER_FRAME]; uint8_t n; } torque;
        struct { uint8_t mode, faults; uint16_t step; } status;
        struct { uint8_t length, unknown_id, crc, counter, range; } rejects;
        struct { float yaw, rate; int16_t yaw_raw; } imu; /* yaw in [-pi, pi) */
        struct { float vx, vy; } vel;
        struct { float angle, rate; } joint;
        struct { float value; } telem;
    } u;
} sw_msg;

/* Rejected-frame counters by kind (and accepted frames). */
typedef struct {
    uint32_t ok;
    uint32_t unknown_id, length, crc, counter, range;
} sw_counts;

/* Alive-counter window (AUTOSAR E2E profile 1's MaxDeltaCounter): a frame whose counter
 * is 1..SW_COUNTER_WINDOW ahead of the last accepted one is accepted (up to WINDOW - 1
 * frames lost before it); 0 ahead is a repetition; further ahead (equivalently up to
 * 15 - WINDOW behind) is a late, replayed or out-of-sequence frame.  Both are rejected
 * without changing the state.  SW_COUNTER_RESYNC consecutive in-sequence frames out of
 * the window (a sender that restarted, or a loss longer than the window) re-synchronise
 * the sequence: the last of them is accepted. */
#define SW_COUNTER_WINDOW 4u
#define SW_COUNTER_RESYNC 3u

/* Receiver: E2E check state (last alive counter per identifier) and counters. */
typedef struct {
    uint8_t last[SW_NUM_SLOTS];   /* last accepted counter per slot            */
    uint8_t seen[SW_NUM_SLOTS];   /* 1 once a slot has had an accepted frame   */
    uint8_t cand[SW_NUM_SLOTS];   /* resync: last out-of-window counter         */
    uint8_t cand_n[SW_NUM_SLOTS]; /* resync: in-sequence out-of-window frames   */
    sw_counts n;
} sw_rx;

/* Transmitter: one alive counter per identifier. */
typedef struct {
    uint8_t next[SW_NUM_SLOTS];
} sw_tx;

/* CRC-8 SAE J1850 (poly 0x1D, init 0xFF, no reflection, final xor 0xFF);
 * check value over "123456789" is 0x4B. crc_in is the running value before the
 * final xor (start with 0xFF); sw_crc8_final applies the xor. */
uint8_t sw_crc8_update(uint8_t crc_in, const uint8_t *p, size_t n);
uint8_t sw_crc8(const uint8_t *p, size_t n);
/* E2E CRC of a frame: over data ID low byte, data ID high byte (data ID = the
 * 11-bit CAN identifier), then data[1..dlc-1]. */
uint8_t sw_frame_crc(const sw_frame *f);

/* Counter slot of an identifier, -1 when it is not in the frame table. */
int sw_slot(uint16_t id);
/* Expected DLC of an identifier, 0 when unknown.  n_joints is needed for torque
 * frames (the last group may be short); pass SW_MAX_JOINTS to accept any. */
uint8_t sw_dlc(uint16_t id, uint8_t n_joints);

/* Sets the alive counter from tx (advancing it) and writes the CRC. */
void sw_protect(sw_tx *tx, sw_frame *f);

/* Packers: fill f (id, dlc, signals) and protect it.  Values are rounded to the
 * nearest count and saturated to the valid range (docs/wire.md). */
void sw_pack_nav_cmd(sw_tx *tx, sw_frame *f, float heading, float speed, uint8_t flags);
void sw_pack_sync(sw_tx *tx, sw_frame *f, uint16_t step);
/* SYNC with flags (SW_SYNC_FLAG_END: the plant stops; step = the step that will not come;
 * SW_SYNC_FLAG_CMD: the period carried a NAV_CMD). */
void sw_pack_sync_flags(sw_tx *tx, sw_frame *f, uint16_t step, uint8_t flags);
/* Torque group g: joints 3g .. 3g+k-1 from tau[0..k-1], k = 1..3. */
void sw_pack_torque(sw_tx *tx, sw_frame *f, uint8_t group, const float *tau, uint8_t k);
void sw_pack_status(sw_tx *tx, sw_frame *f, uint8_t mode, uint8_t faults, uint16_t step);
void sw_pack_rejects(sw_tx *tx, sw_frame *f, const sw_counts *c);
/* yaw in rad, any value: sent modulo 2 pi. */
void sw_pack_imu(sw_tx *tx, sw_frame *f, float yaw, float rate);
void sw_pack_body_vel(sw_tx *tx, sw_frame *f, float vx, float vy);
void sw_pack_joint(sw_tx *tx, sw_frame *f, uint8_t joint, float angle, float rate);
void sw_pack_telem(sw_tx *tx, sw_frame *f, uint8_t index, float value);

/* Unpacks a frame without the E2E checks: SW_OK, SW_REJ_UNKNOWN_ID, SW_REJ_LENGTH
 * or SW_REJ_RANGE.  n_joints as for sw_dlc. */
sw_result sw_unpack(const sw_frame *f, uint8_t n_joints, sw_msg *m);

void sw_rx_init(sw_rx *rx);
/* Full receive check in the order: identifier, length, CRC, range, alive counter
 * (SW_COUNTER_WINDOW).  Counts the verdict in rx->n.  Only an accepted frame moves the
 * sequence: a frame failing any check leaves last/seen as they were (a rejected
 * out-of-window counter only feeds the resync candidate).  On SW_OK, m holds the decoded
 * frame; on a rejection m is unspecified. */
sw_result sw_rx_accept(sw_rx *rx, const sw_frame *f, uint8_t n_joints, sw_msg *m);

/* Forget the sequence of identifier id: its next frame is accepted with any counter, as
 * a first frame.  For a sender silent past its timeout, which the receiver then treats as
 * a new (restarted) sender. */
void sw_rx_forget(sw_rx *rx, uint16_t id);

void sw_tx_init(sw_tx *tx);

/* Number of torque frames for n_joints joints. */
static inline uint8_t sw_torque_groups(uint8_t n_joints)
{
    return (uint8_t)((n_joints + SW_TORQUE_PER_FRAME - 1) / SW_TORQUE_PER_FRAME);
}

#endif
