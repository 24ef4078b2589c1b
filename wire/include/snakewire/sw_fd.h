/* sw_fd.h: the protocol's CAN FD layout (docs/wire.md, "CAN FD layout").
 *
 * On a CAN FD bus (1 Mbit/s arbitration, 5 Mbit/s data, bit-rate switch) the joint
 * states and the torque commands travel packed, several joints to a frame:
 *   JOINT_STATES_FD_g  0x340 + g  joints 15g .. 15g+14: Angle, Rate int16 each
 *   TORQUE_CMD_FD_g    0x140 + g  joints 30g .. 30g+29: Tau int16 each
 * with the scalings and ranges of the classic frames.  Every other frame keeps its
 * classic id and bytes (sw_wire.h), sent as an FD frame of the same length.
 * A packed frame is protected per frame, E2E-profile-5 style, because CRC-8 is too
 * short for 64 bytes:
 *   bytes 0-1     CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no
 *                 final xor; check "123456789" = 0x29B1), little-endian, over the
 *                 id low byte, id high byte, then bytes 2 .. len-1,
 *   byte 2 [3:0]  4-bit alive counter, one sequence per identifier,
 *   byte 2 [7:4]  reserved, 0,
 *   bytes 3 ..    the signals, little-endian; bytes after them up to the FD length
 *                 (8, 12, 16, 20, 24, 32, 48, 64) are 0.
 * The receiver checks identifier, length, CRC, range (padding and reserved bits
 * included) and the alive counter (the classic window: SW_COUNTER_WINDOW,
 * SW_COUNTER_RESYNC), and only an accepted frame changes anything.
 *
 * Portable C99 like sw_wire.c (float32, no heap, no stdio, no libm), a compilation unit
 * of its own: the host library has it, the classic MCU image does not link it. */
#ifndef SW_FD_H
#define SW_FD_H

#include "snakewire/sw_wire.h"

#define SW_FD_MAX_LEN 64u
#define SW_FD_ID_TORQUE_BASE 0x140u /* + group g: torques of joints 30g .. 30g+29 */
#define SW_FD_ID_JOINTS_BASE 0x340u /* + group g: states of joints 15g .. 15g+14  */
#define SW_FD_JOINTS_PER_FRAME 15u
#define SW_FD_TORQUE_PER_FRAME 30u
#define SW_FD_JOINT_GROUPS ((SW_MAX_JOINTS + SW_FD_JOINTS_PER_FRAME - 1u) / SW_FD_JOINTS_PER_FRAME)
#define SW_FD_TORQUE_GROUPS ((SW_MAX_JOINTS + SW_FD_TORQUE_PER_FRAME - 1u) / SW_FD_TORQUE_PER_FRAME)
#define SW_FD_SLOTS (SW_FD_JOINT_GROUPS + SW_FD_TORQUE_GROUPS)
#define SW_FD_HEADER 3u /* CRC-16, counter byte */

/* sw_fdframe.flags */
#define SW_FD_FDF 0x1u /* a CAN FD frame (else classic)   */
#define SW_FD_BRS 0x2u /* bit-rate switch in the data phase */

typedef struct {
    uint16_t id;    /* 11-bit identifier                                */
    uint8_t len;    /* 0..8, 12, 16, 20, 24, 32, 48, 64 (classic: 0..8) */
    uint8_t flags;  /* SW_FD_FDF, SW_FD_BRS                             */
    uint8_t data[SW_FD_MAX_LEN];
} sw_fdframe;

typedef enum { SW_FD_T_JOINTS, SW_FD_T_TORQUE } sw_fd_type;

/* A decoded packed frame, physical units. */
typedef struct {
    sw_fd_type type;
    uint8_t group;   /* g of the identifier                          */
    uint8_t first;   /* first joint (0-based): 15g or 30g            */
    uint8_t n;       /* joints in the frame                          */
    uint8_t counter;
    float a[SW_FD_TORQUE_PER_FRAME]; /* angle (joints) or tau (torque)   */
    float b[SW_FD_JOINTS_PER_FRAME]; /* rate (joints)                    */
} sw_fdmsg;

typedef struct {
    uint8_t next[SW_FD_SLOTS];
} sw_fd_tx;

typedef struct {
    uint8_t last[SW_FD_SLOTS], seen[SW_FD_SLOTS], cand[SW_FD_SLOTS], cand_n[SW_FD_SLOTS];
    sw_counts n;
} sw_fd_rx;

/* CRC-16/CCITT-FALSE; crc_in the running value (start with 0xFFFF), no final xor. */
uint16_t sw_crc16_update(uint16_t crc_in, const uint8_t *p, size_t n);
uint16_t sw_crc16(const uint8_t *p, size_t n);
/* E2E CRC of a packed frame (above). */
uint16_t sw_fd_frame_crc(const sw_fdframe *f);

/* The smallest CAN FD data length >= n (n <= 64), else 0. */
uint8_t sw_fd_len(unsigned n);
/* The DLC code (0..15) of an FD data length, -1 when len is not one. */
int sw_fd_dlc_code(unsigned len);

/* Packed frames for n_joints joints. */
uint8_t sw_fd_joint_groups(uint8_t n_joints);
uint8_t sw_fd_torque_groups(uint8_t n_joints);
/* True for the identifier of a packed frame (any group). */
bool sw_fd_is_packed(uint16_t id);
/* Length of packed frame id on a robot of n_joints joints, 0 when it has no such frame. */
uint8_t sw_fd_packed_len(uint16_t id, uint8_t n_joints);

void sw_fd_tx_init(sw_fd_tx *tx);
void sw_fd_rx_init(sw_fd_rx *rx);

/* Packers: group g, k joints (1 .. 15 or 1 .. 30) from the arrays' elements 0..k-1,
 * rounded and saturated as the classic packers do; the frame is FD with BRS. */
void sw_fd_pack_joints(sw_fd_tx *tx, sw_fdframe *f, uint8_t group, const float *angle,
                       const float *rate, uint8_t k);
void sw_fd_pack_torque(sw_fd_tx *tx, sw_fdframe *f, uint8_t group, const float *tau, uint8_t k);

/* Full receive check of a packed frame (identifier, length, CRC, range, alive counter),
 * counted in rx->n; SW_OK fills m.  A rejected frame changes nothing but the count
 * (and the resync candidate of an out-of-window counter). */
sw_result sw_fd_rx_accept(sw_fd_rx *rx, const sw_fdframe *f, uint8_t n_joints, sw_fdmsg *m);

/* Forget every sequence (a peer silent past its timeout, sw_rx_forget). */
void sw_fd_rx_forget_all(sw_fd_rx *rx);

#endif
