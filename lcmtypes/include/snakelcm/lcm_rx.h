/* lcm_rx.h: checked reception of the snake LCM messages (docs/wire.md, "LCM input checks").
 *
 * Every received message is checked where it enters, before a handler sees it, in this
 * order; the first check that fails is the message's refusal reason:
 *   fingerprint  fewer than 8 bytes, or another type's fingerprint (hash);
 *   count        an array count (read from the raw bytes) negative or above the type's
 *                bound below (checked before the generated decoder allocates anything);
 *   length       the buffer is not exactly as long as the type and its counts make it;
 *   value        a value outside its valid range or not finite (per type, below).
 * A refused message changes nothing and is counted by reason (snake_rx_counts); the first
 * refusal on a subscription is printed once on stderr, the rest only counted.  A message
 * that passes decodes exactly (re-encoding it gives the same bytes).
 *
 * Values checked:
 *   can_batch_t   every frame: id 0..0x7FF, dlc 0..8, data bytes beyond dlc 0;
 *   nav_cmd_t     step >= -1, t and target finite, heading finite and |heading| <=
 *                 max_heading, speed finite in [0, max_speed], flags only the bits of
 *                 flag_mask, 0 <= state < n_states, 0 <= waypoint < n_waypoints;
 *   pose_t        step >= 0, every number finite;
 *   range_scan_t  step >= 0, t, origin, angles finite, range_max finite > 0, every range
 *                 >= 0 and not NaN (+inf: no return).
 * status_t, sensors_t and torque_cmd_t get the fingerprint, count and length checks.
 */
#ifndef SNAKELCM_LCM_RX_H
#define SNAKELCM_LCM_RX_H

#include <stddef.h>
#include <stdint.h>

#include <lcm/lcm.h>

#include "lcmtypes/snake_can_batch_t.h"
#include "lcmtypes/snake_canfd_batch_t.h"
#include "lcmtypes/snake_nav_cmd_t.h"
#include "lcmtypes/snake_pose_t.h"
#include "lcmtypes/snake_range_scan_t.h"

/* Array bounds (the most a sender of this project puts in one message). */
#define SNAKE_RX_MAX_FRAMES 256  /* can_batch_t.n: bus/ publishes at most 256 per batch  */
#define SNAKE_RX_MAX_LINKS 64    /* pose_t.n_links: snake-sim sends at most 64 links    */
#define SNAKE_RX_MAX_BEAMS 1081  /* range_scan_t.n: the range sensor's most beams       */
#define SNAKE_RX_MAX_JOINTS 63   /* sensors_t, torque_cmd_t: joints a bus can carry      */

typedef enum {
    SNAKE_RX_OK = 0,
    SNAKE_RX_FINGERPRINT = 1,
    SNAKE_RX_COUNT = 2,
    SNAKE_RX_LENGTH = 3,
    SNAKE_RX_VALUE = 4
} snake_rx_reason;
#define SNAKE_RX_N_REASONS 5

typedef enum {
    SNAKE_RX_CAN_BATCH, SNAKE_RX_NAV_CMD, SNAKE_RX_POSE, SNAKE_RX_RANGE_SCAN,
    SNAKE_RX_STATUS, SNAKE_RX_SENSORS, SNAKE_RX_TORQUE_CMD, SNAKE_RX_CANFD_BATCH
} snake_rx_type;
#define SNAKE_RX_N_TYPES 8

/* "ok", "fingerprint", "count", "length", "value". */
const char *snake_rx_reason_name(snake_rx_reason r);

/* Per subscription: messages accepted and refused by reason ([SNAKE_RX_OK] unused). */
typedef struct snake_rx_counts {
    const char *channel;
    uint64_t accepted;
    uint64_t rejected[SNAKE_RX_N_REASONS];
    int printed;       /* the one stderr line was printed (or quiet) */
} snake_rx_counts;
uint64_t snake_rx_rejected(const snake_rx_counts *c); /* all reasons */

/* The structural checks alone (fingerprint, count, length) of a raw buffer of type t. */
snake_rx_reason snake_rx_check_raw(snake_rx_type t, const void *buf, size_t len, char *why,
                                   size_t whylen);

typedef struct {
    float max_heading;  /* rad, |heading| <= (NAV_CMD's HeadingCmd range)  */
    float max_speed;    /* m/s, speed in [0, max_speed] (SpeedCmd range)    */
    int flag_mask;      /* flag bits allowed (NAV_CMD: start 1, stop 2)     */
    int n_states;       /* state in [0, n_states)                           */
    int n_waypoints;    /* waypoint in [0, n_waypoints)                     */
} snake_rx_nav_limits;

/* Checked decoders: SNAKE_RX_OK and *m decoded (free with the type's _decode_cleanup), or
 * the reason (nothing allocated, *m zeroed); why (may be NULL) gets a one-line detail. */
snake_rx_reason snake_rx_decode_can_batch(const void *buf, size_t len, snake_can_batch_t *m,
                                          char *why, size_t whylen);
/* A CAN FD batch: ids 11-bit, flags only FD (1) and bit-rate switch (2), a length CAN FD
 * has (0..8, 12, 16, 20, 24, 32, 48, 64; a classic frame 0..8), bytes beyond it 0. */
snake_rx_reason snake_rx_decode_canfd_batch(const void *buf, size_t len, snake_canfd_batch_t *m,
                                            char *why, size_t whylen);
snake_rx_reason snake_rx_decode_nav_cmd(const void *buf, size_t len, const snake_rx_nav_limits *lim,
                                        snake_nav_cmd_t *m, char *why, size_t whylen);
snake_rx_reason snake_rx_decode_pose(const void *buf, size_t len, snake_pose_t *m, char *why,
                                     size_t whylen);
snake_rx_reason snake_rx_decode_range_scan(const void *buf, size_t len, snake_range_scan_t *m,
                                           char *why, size_t whylen);

/* Checked subscriptions: the handler sees only accepted messages; counts (the caller's,
 * kept for the summary) are updated for every message.  who names the program in the one
 * stderr line (NULL: never printed).  lcm NULL: a subscription fed only by snake_rx_feed.
 * NULL when LCM cannot subscribe. */
typedef struct snake_rx_sub snake_rx_sub;
snake_rx_sub *snake_rx_subscribe_can_batch(lcm_t *lcm, const char *channel,
                                           void (*h)(const snake_can_batch_t *, void *),
                                           void *user, snake_rx_counts *counts, const char *who);
snake_rx_sub *snake_rx_subscribe_canfd_batch(lcm_t *lcm, const char *channel,
                                             void (*h)(const snake_canfd_batch_t *, void *),
                                             void *user, snake_rx_counts *counts,
                                             const char *who);
snake_rx_sub *snake_rx_subscribe_nav_cmd(lcm_t *lcm, const char *channel,
                                         const snake_rx_nav_limits *lim,
                                         void (*h)(const snake_nav_cmd_t *, void *), void *user,
                                         snake_rx_counts *counts, const char *who);
snake_rx_sub *snake_rx_subscribe_pose(lcm_t *lcm, const char *channel,
                                      void (*h)(const snake_pose_t *, void *), void *user,
                                      snake_rx_counts *counts, const char *who);
snake_rx_sub *snake_rx_subscribe_range_scan(lcm_t *lcm, const char *channel,
                                            void (*h)(const snake_range_scan_t *, void *),
                                            void *user, snake_rx_counts *counts, const char *who);
/* While a subscription's handler runs: the message's lcm_recv_buf_t.recv_utime (us,
 * CLOCK_REALTIME: udpm stamps it from the kernel's SO_TIMESTAMP, memq at the publish);
 * 0 outside a handler and for a message given to snake_rx_feed. */
int64_t snake_rx_recv_utime(const snake_rx_sub *s);
/* LCM's receive queue of the subscription, in messages. */
void snake_rx_set_queue_capacity(snake_rx_sub *s, int n);
void snake_rx_unsubscribe(lcm_t *lcm, snake_rx_sub *s);

/* One received buffer through a subscription's checks and handler, without LCM (tests,
 * fuzzing): the reason, counted as a received message would be. */
snake_rx_reason snake_rx_feed(snake_rx_sub *s, const void *buf, size_t len);

#endif
